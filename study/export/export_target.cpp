#include "study/export/export_target.hpp"

#include "common/output_file.hpp"
#include "study/store/audit.hpp"
#include "study/store/provenance.hpp"

namespace heritage::study {

common::Status check_export_target(const ExportTarget& t) {
  if (t.out.empty()) return common::bad_input("--out", "", "required: the file to export to");
  if (t.provenance_out.empty())
    return common::bad_input("--provenance", "",
                             "required: the file for the export's provenance (build, protocol and plan hashes, seed, chain head, "
                             "devices), e.g. --provenance " + t.out.string() + ".provenance.json");
  if (common::same_output_file(t.out, t.provenance_out))
    return common::bad_input(t.provenance_out.string(), "--provenance", "names the same file as --out");
  HERITAGE_TRY(common::check_output_path(t.out, t.replace_existing, "--out"));
  return common::check_output_path(t.provenance_out, t.replace_existing, "--provenance");
}

common::Status commit_export(store::Database& db, const ExportTarget& t, std::string_view format, const std::string& sha256,
                             std::uint64_t bytes, nlohmann::ordered_json details) {
  const auto tmp = common::temporary_sibling(t.out), provenance_tmp = common::temporary_sibling(t.provenance_out);
  std::error_code ec;
  auto fail = [&](common::Error e) -> common::Error {
    std::filesystem::remove(tmp, ec);
    std::filesystem::remove(provenance_tmp, ec);
    return e;
  };
  auto provenance = store::read_provenance(db);  // as of before this export's audit row
  if (!provenance.ok()) return fail(provenance.error());
  const nlohmann::ordered_json sidecar = {
      {"format", "heritage.provenance.v1"},
      {"export", {{"file", t.out.filename().string()}, {"format", format}, {"sha256", sha256}, {"bytes", bytes}}},
      {"provenance", store::provenance_json(*provenance)}};
  const std::string sidecar_bytes = sidecar.dump(2) + "\n";
  if (auto w = common::write_temporary(provenance_tmp, sidecar_bytes, t.provenance_out); !w.ok()) return fail(w.error());

  details["provenance_file"] = t.provenance_out.string();
  details["provenance_sha256"] = store::sha256_hex(sidecar_bytes);
  details["chain_head"] = store::describe_head(provenance->chain_head);
  // Audit first: if the audit row cannot be written, no file appears.
  auto tx = store::Transaction::begin(db);
  if (!tx.ok()) return fail(tx.error());
  if (auto a = store::append_audit(db, {t.at_utc, t.actor, "export", t.out.filename().string(), details.dump()}); !a.ok())
    return fail(a.error());
  // A file already moved into place is removed again if a later step fails:
  // without the committed audit row it is not an export.
  std::filesystem::rename(tmp, t.out, ec);
  if (ec) return fail(common::failure(t.out.string(), "", "cannot move the export into place: " + ec.message()));
  std::filesystem::rename(provenance_tmp, t.provenance_out, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(t.out, ec);
    return fail(common::failure(t.provenance_out.string(), "", "cannot move the provenance into place: " + why));
  }
  if (auto c = tx->commit(); !c.ok()) {
    std::filesystem::remove(t.out, ec);
    std::filesystem::remove(t.provenance_out, ec);
    return c.error();
  }
  return {};
}

}  // namespace heritage::study
