// Registers the study subcommands: study init|enroll|status|withdraw|correct|verify|export.
// Each opens the database, does one thing through the study API and the
// store's typed queries (no SQL here), and prints a short human report.
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "common/clock.hpp"
#include "common/output_file.hpp"
#include "study/cli/commands.hpp"
#include "study/enrollment/allocation.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/export/export.hpp"
#include "study/export/telemetry_export.hpp"
#include "study/protocol/loader.hpp"
#include "study/session/correction.hpp"
#include "study/session/record_check.hpp"
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "study/store/allocation_slots.hpp"
#include "study/store/migrations.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/provenance.hpp"
#include "study/store/row_chain.hpp"
#include "study/store/study_store.hpp"
#include "study/store/trials.hpp"
#ifdef HERITAGE_HAVE_ANALYSIS
#include "analysis/r_script.hpp"
#endif

namespace heritage::cli {

namespace {

using study::store::Database;

struct InitArgs {
  std::string protocol;
  std::string db;
};

struct EnrollArgs {
  std::string db;
  std::string gender;
  std::optional<int> age;
};

struct DbArgs {
  std::string db;
};

struct VerifyArgs {
  std::string db;
  std::optional<std::string> expect_head;
  std::optional<std::string> export_file;
};

struct WithdrawArgs {
  std::string db;
  std::string participant;
  std::string reason;
};

struct CorrectArgs {
  std::string db;
  std::string table;
  std::string row;
  std::vector<std::string> columns;
  std::vector<std::string> values;
  std::string reason;
};

struct ExportArgs {
  std::string db;
  std::string format;
  std::string out;
  std::string provenance;  // the export's provenance file (required)
  std::string r_script;    // written only when named (csv only)
  bool force = false;    // replace existing files
};

// One line on the analysis plan's seal, for status and verify.
std::string describe_plan_seal(const study::store::PlanSeal& seal) {
  if (!seal.ok()) return "BROKEN: " + *seal.problem;
  if (!seal.plan_sha256) return "none (the protocol declares no analysis plan)";
  if (!seal.seal_table)
    return "sha256 " + *seal.plan_sha256 + ", NOT sealed (the schema predates the seal; a command that writes to the study migrates it)";
  return "sealed, sha256 " + *seal.sealed_sha256 + " (at " + seal.sealed_utc + ")";
}

int run_init(const InitArgs& args, Context& ctx) {
  auto protocol = study::load_protocol(args.protocol);
  if (!protocol.ok()) return ctx.fail(protocol.error());
  // The snapshot records where the protocol came from, so later commands can
  // find its scenes from any working directory.
  protocol->source_path = std::filesystem::absolute(protocol->source_path).lexically_normal();
  auto rows = study::generate_allocation(*protocol);
  if (!rows.ok()) return ctx.fail(rows.error());
  study::store::CreateOptions options;
  options.at_utc = common::system_utc_now();
  options.populate = [&rows](Database& db, const study::Protocol&) { return study::write_allocation(db, *rows); };
  if (auto s = study::store::create_study(args.db, *protocol, options); !s.ok()) return ctx.fail(s.error());
  const auto& wall = protocol->haptics.wall_check;
  ctx.out << "created study '" << protocol->id << "' in " << args.db << " (target N = " << protocol->target_n << ")\n";
  std::map<std::string, int> per_stratum;
  for (const auto& r : *rows) ++per_stratum[r.stratum];
  ctx.out << "sealed allocation sequence: " << rows->size() << " slots in " << per_stratum.size() << " strata (";
  bool first = true;
  for (const auto& [s, n] : per_stratum) {
    ctx.out << (first ? "" : ", ") << s << " " << n;
    first = false;
  }
  ctx.out << "), stratified permuted blocks of sizes";
  for (int b : protocol->stratification.block_sizes) ctx.out << ' ' << b;
  ctx.out << ", seed " << protocol->seed << "\n";
  if (protocol->analysis_plan) {
    const auto plan_sha = study::store::analysis_plan_sha256(protocol->source_text);
    ctx.out << "sealed analysis plan: " << protocol->analysis_plan->hypotheses.size() << " hypotheses, "
            << protocol->analysis_plan->measures.size() << " planned measures, sha256 " << plan_sha.value_or("?") << "\n";
  }
  if (!wall.ok())
    ctx.out << "note: " << wall.explanation << "; the protocol "
            << (protocol->haptics.passivity_control ? "enables passivity control" : "overrides the device limit")
            << ", so it runs\n";
  return 0;
}

int run_enroll(const EnrollArgs& args, Context& ctx) {
  if (args.gender.size() != 1 || std::string("FMX").find(args.gender[0]) == std::string::npos)
    return ctx.fail(common::bad_input("--gender", "", "must be F, M or X"));
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  auto protocol = study::study_protocol(*db);
  if (!protocol.ok()) return ctx.fail(protocol.error());
  study::EnrollRequest request;
  request.gender = args.gender[0];
  request.age_years = args.age;
  auto e = study::enroll(*db, *protocol, request, {common::system_utc_now(), "cli", study::system_code_source()});
  if (!e.ok()) return ctx.fail(e.error());
  ctx.out << "participant " << e->code << "\n";
  ctx.out << "arm: " << study::arm_label(e->allocation.arm) << "\n";
  if (e->allocation.sub_arm) ctx.out << "sub-arm: " << *e->allocation.sub_arm << "\n";
  ctx.out << "order:";
  for (size_t i = 0; i < e->allocation.within_order.size(); ++i)
    ctx.out << (i ? ", " : " ") << e->allocation.within_order[i];
  ctx.out << "\n";
  return 0;
}

// Read-only summary queries for the CONSORT flow (CONSORT 2010 item 13).
int run_status(const DbArgs& args, Context& ctx) {
  auto db = study::store::open_study(args.db, /*read_only=*/true);
  if (!db.ok()) return ctx.fail(db.error());
  auto data = study::load_export_data(*db);
  if (!data.ok()) return ctx.fail(data.error());
  auto design = study::store::read_snapshot_design(*db);
  if (!design.ok()) return ctx.fail(design.error());
  const int target_n = design->target_n;
  auto slots_per_stratum = study::store::slots_per_stratum(*db);
  if (!slots_per_stratum.ok()) return ctx.fail(slots_per_stratum.error());
  const std::map<std::string, int>& table = *slots_per_stratum;
  struct ArmFlow {
    int allocated = 0, in_progress = 0, completed = 0, withdrawn = 0, aborted = 0, analysable = 0;
    std::map<std::string, int> per_stratum;
  };
  std::map<std::string, ArmFlow> arms;
  std::vector<std::string> arm_order;
  for (const auto& p : data->participants) {
    const std::string arm = study::arm_label(p.allocation.arm);
    if (!arms.count(arm)) arm_order.push_back(arm);
    ArmFlow& f = arms[arm];
    ++f.allocated;
    ++f.per_stratum[p.allocation.stratum];
    if (p.withdrawal_reason) ++f.withdrawn;
    else if (p.session_state == "complete") ++f.completed;
    else if (p.session_state == "aborted") ++f.aborted;
    else ++f.in_progress;
    f.analysable += p.analysable;
  }
  int slots = 0;
  for (const auto& [s, n] : table) slots += n;
  ctx.out << "study '" << data->protocol_id << "': " << data->participants.size() << " enrolled of target N = " << target_n
          << "; sealed allocation table " << slots << " slots (";
  bool first = true;
  for (const auto& [s, n] : table) {
    ctx.out << (first ? "" : ", ") << s << " " << n;
    first = false;
  }
  ctx.out << ")\n\n";
  ctx.out << "CONSORT flow per arm\n";
  for (const auto& arm : arm_order) {
    const ArmFlow& f = arms[arm];
    ctx.out << "  " << arm << "\n";
    ctx.out << "    allocated   " << f.allocated << " (";
    first = true;
    for (const auto& [s, n] : f.per_stratum) {
      ctx.out << (first ? "" : ", ") << s << " " << n;
      first = false;
    }
    ctx.out << ")\n";
    ctx.out << "    in progress " << f.in_progress << "\n";
    ctx.out << "    completed   " << f.completed << "\n";
    ctx.out << "    withdrawn   " << f.withdrawn << "\n";
    ctx.out << "    aborted     " << f.aborted << "\n";
    ctx.out << "    analysable  " << f.analysable << "\n";
  }
  bool any_withdrawn = false;
  for (const auto& p : data->participants)
    if (p.withdrawal_reason) {
      if (!any_withdrawn) ctx.out << "\nwithdrawn, with reasons\n";
      any_withdrawn = true;
      ctx.out << "  " << p.code << " (" << study::arm_label(p.allocation.arm) << "): " << *p.withdrawal_reason << "\n";
    }
  // Sessions with a trial still `running` (the process stopped mid-trial or is
  // running it now) and trials already marked interrupted on resume.
  auto unfinished = study::store::unfinished_trials(*db);
  if (!unfinished.ok()) return ctx.fail(unfinished.error());
  if (!unfinished->empty()) ctx.out << "\ninterrupted sessions (running: resume to mark it interrupted and continue)\n";
  for (const auto& u : *unfinished)
    ctx.out << "  " << u.code << ": " << u.trial.task << " trial " << u.trial.trial_index << " attempt " << u.trial.attempt << " "
            << u.trial.status << " (started " << u.trial.started_utc << ")\n";
  if (unfinished->empty()) ctx.out << "\nno interrupted sessions\n";
  if (data->corrected_cells > 0)
    ctx.out << "\n" << data->corrected_cells
            << " exported cells carry corrections (originals kept in the database; `study export` flags them)\n";
  auto head = study::store::chain_head(*db);
  if (!head.ok()) return ctx.fail(head.error());
  ctx.out << "\nchain head: " << study::store::describe_head(*head)
          << "\n(note it, e.g. in the lab book; `study verify --expect-head` checks the data still pass through it)\n";
  auto seal = study::store::read_plan_seal(*db);
  if (!seal.ok()) return ctx.fail(seal.error());
  ctx.out << "analysis plan: " << describe_plan_seal(*seal) << "\n";
  return 0;
}

int run_withdraw(const WithdrawArgs& args, Context& ctx) {
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  if (auto s = study::withdraw_participant(*db, args.participant, args.reason, common::system_utc_now(), "cli"); !s.ok())
    return ctx.fail(s.error());
  ctx.out << "withdrew " << args.participant << "; their data stays in the study and the withdrawal is audited\n";
  return 0;
}

int run_correct(const CorrectArgs& args, Context& ctx) {
  if (args.columns.size() != args.values.size())
    return ctx.fail(common::bad_input("--value", "", "give one --value per --column (" + std::to_string(args.columns.size()) +
                                                         " columns, " + std::to_string(args.values.size()) + " values)"));
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  study::CorrectionEdit edit{args.table, args.row, {}, args.reason};
  for (size_t i = 0; i < args.columns.size(); ++i) edit.values.emplace_back(args.columns[i], args.values[i]);
  auto appended = study::append_correction(*db, edit, common::system_utc_now(), "cli");
  if (!appended.ok()) return ctx.fail(appended.error());
  for (const auto& c : *appended)
    ctx.out << "correction " << c.id << ": " << c.table << " " << c.row_key << " " << c.column << ": "
            << c.old_value.value_or("NULL") << " -> " << c.new_value.value_or("NULL") << "\n";
  ctx.out << "appended and audited; the original values stay in the database, and exports show the corrected ones "
             "(named in their `corrected` column)\n";
  return 0;
}

int run_verify(const VerifyArgs& args, Context& ctx) {
  if (args.expect_head &&
      (args.expect_head->size() != 64 || args.expect_head->find_first_not_of("0123456789abcdef") != std::string::npos))
    return ctx.fail(common::bad_input("--expect-head", "", "must be a chain head: 64 lowercase hex digits, as `study status` prints it"));
  auto db = Database::open(args.db, study::store::OpenOptions{.read_only = true, .integrity_check = false});
  if (!db.ok()) return ctx.fail(db.error());
  auto version = study::store::schema_version(*db);
  if (!version.ok()) return ctx.fail(version.error());
  if (*version == 0) return ctx.fail(common::bad_input(args.db, "", "is not a Heritage study database (no schema_version)"));
  if (*version > study::store::latest_schema_version())
    return ctx.fail(common::bad_input(args.db, "schema_version",
                                      "database schema version " + std::to_string(*version) +
                                          " is newer than this build of heritage knows (" +
                                          std::to_string(study::store::latest_schema_version()) + "); use a newer heritage"));
  bool ok = true;
  if (auto s = db->check_integrity(); s.ok()) {
    ctx.out << "integrity: ok\n";
  } else {
    ok = false;
    ctx.out << "integrity: FAILED: " << s.error().reason << "\n";
  }
  auto audit = study::store::verify_audit(*db);
  if (!audit.ok()) return ctx.fail(audit.error());
  if (audit->ok()) {
    ctx.out << "audit chain: ok (" << audit->rows << " rows)\n";
  } else {
    ok = false;
    ctx.out << "audit chain: BROKEN at row " << *audit->first_broken_seq << ": " << audit->problem << "\n";
  }
  auto has_chain = study::store::has_table(*db, "row_chain");
  if (!has_chain.ok()) return ctx.fail(has_chain.error());
  if (!*has_chain) {
    ctx.out << "row chain: none (schema version " << *version
            << " predates it; a command that writes to the study, e.g. `study export`, migrates it and chains its rows)\n";
    if (args.expect_head) {
      ok = false;
      ctx.out << "expected head: NOT in the chain (there is no row chain)\n";
    }
  } else {
    auto chain = study::store::verify_row_chain(*db, args.expect_head);
    if (!chain.ok()) return ctx.fail(chain.error());
    auto head = study::store::chain_head(*db);
    if (!head.ok()) return ctx.fail(head.error());
    if (chain->ok()) {
      ctx.out << "row chain: ok (" << chain->rows << " rows match their latest of " << chain->entries << " chain entries; head "
              << study::store::describe_head(*head) << ")\n";
    } else {
      ok = false;
      ctx.out << "row chain: BROKEN: " << *chain->problem << "\n";
    }
    if (args.expect_head) {
      if (chain->ok() && chain->expected_head_found) {
        ctx.out << "expected head: found in the chain\n";
      } else {
        ok = false;
        ctx.out << "expected head: NOT in the chain" << (chain->ok() ? " (rows were removed since it was noted, or this is another database)" : "") << "\n";
      }
    }
  }
  if (args.export_file) {
    auto check = study::store::check_export_file(*db, *args.export_file);
    if (!check.ok()) return ctx.fail(check.error());
    if (check->audit_seq) {
      ctx.out << "export " << *args.export_file << ": ok (" << (check->is_sidecar ? "the provenance of the export" : "the export")
              << " written by audit row " << *check->audit_seq << ", sha256 " << check->sha256 << ")\n";
    } else {
      ok = false;
      ctx.out << "export " << *args.export_file << ": does NOT match any export this database wrote (sha256 " << check->sha256
              << "; edited, or from another database)\n";
    }
  }
  auto seal = study::store::read_plan_seal(*db);
  if (!seal.ok()) return ctx.fail(seal.error());
  if (!seal->ok()) ok = false;
  ctx.out << "analysis plan: " << describe_plan_seal(*seal) << "\n";
  auto corrections = study::verify_corrections(*db);
  if (!corrections.ok()) return ctx.fail(corrections.error());
  if (corrections->ok()) {
    ctx.out << "corrections: ok (" << corrections->corrections << ", each matching its audit row and chained to the stored value)\n";
  } else {
    ok = false;
    ctx.out << "corrections: BROKEN at correction " << *corrections->first_bad_id << ": " << corrections->problem << "\n";
  }
  auto records = study::verify_session_records(*db);
  if (!records.ok()) return ctx.fail(records.error());
  if (records->ok()) {
    ctx.out << "session records: ok (" << records->tlx_presentations << " NASA-TLX presentations, "
            << records->practice_skips << " declined practice trials, " << records->task_aborts
            << " aborted tasks, each matching its audit row)\n";
  } else {
    ok = false;
    ctx.out << "session records: BROKEN: " << *records->problem << "\n";
  }
  if (!ok) {
    ctx.exit_code = 1;
    return 1;
  }
  return 0;
}

study::ExportTarget export_target(const ExportArgs& args) {
  return {args.out, args.provenance, common::system_utc_now(), "cli", args.force};
}

int run_telemetry_export(const ExportArgs& args, Context& ctx) {
  if (!args.r_script.empty())
    return ctx.fail(common::bad_input("--r-script", "", "an R script reads the long CSV: use it with --format csv"));
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  auto summary = study::export_telemetry_csv(*db, export_target(args));
  if (!summary.ok()) return ctx.fail(summary.error());
  ctx.out << "wrote " << args.out << " (telemetry-csv, " << summary->rows << " samples of " << summary->trials << " trials, "
          << summary->bytes << " bytes) and its provenance " << args.provenance << "\n";
  return 0;
}

int run_export(const ExportArgs& args, Context& ctx) {
  if (args.format == "telemetry-csv") return run_telemetry_export(args, ctx);
  auto format = study::parse_export_format(args.format);
  if (!format.ok()) return ctx.fail(format.error());
  const auto target = export_target(args);
  // Everything named is checked before anything is written.
  if (auto t = study::check_export_target(target); !t.ok()) return ctx.fail(t.error());
  if (!args.r_script.empty()) {
#ifndef HERITAGE_HAVE_ANALYSIS
    return ctx.fail(common::bad_input("--r-script", "", "this build has no analysis module"));
#endif
    if (*format != study::ExportFormat::csv)
      return ctx.fail(common::bad_input("--r-script", "", "an R script reads the long CSV: use it with --format csv"));
    if (common::same_output_file(args.r_script, args.out) || common::same_output_file(args.r_script, args.provenance))
      return ctx.fail(common::bad_input(args.r_script, "--r-script", "names the same file as --out or --provenance"));
    if (auto c = common::check_output_path(args.r_script, args.force, "--r-script"); !c.ok()) return ctx.fail(c.error());
  }
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  auto provenance = study::store::read_provenance(*db);  // as the provenance file has it: before the export's audit row
  if (!provenance.ok()) return ctx.fail(provenance.error());
  auto bytes = study::export_study(*db, *format, target);
  if (!bytes.ok()) return ctx.fail(bytes.error());
  ctx.out << "wrote " << args.out << " (" << study::to_string(*format) << ", " << bytes->size() << " bytes) and its provenance "
          << args.provenance << "\n";
  study::store::write_provenance_lines(ctx.out, *provenance, "  ");
#ifdef HERITAGE_HAVE_ANALYSIS
  if (!args.r_script.empty()) {
    auto data = study::load_export_data(*db);
    if (!data.ok()) return ctx.fail(data.error());
    analysis::RScriptSpec spec;
    const std::filesystem::path script(args.r_script);
    const auto folder = std::filesystem::absolute(script).parent_path();
    spec.csv_path = std::filesystem::absolute(args.out).lexically_relative(folder).generic_string();
    spec.dv = data->metric_units.count("tct_s") || data->metric_units.empty() ? "tct_s" : data->metric_units.begin()->first;
    spec.subject = "participant";
    for (const auto& [factor, levels] : data->between) spec.between.push_back(factor);
    spec.within = {data->within_factor};
    spec.filter_column = "analysable";
    spec.filter_value = "1";
    std::ostringstream f;
    f << "# Provenance of the data this script analyses (heritage study export):\n";
    study::store::write_provenance_lines(f, *provenance, "# ");
    analysis::write_r_script(f, spec);
    if (auto w = common::write_output_file(script, f.str(), args.force, "--r-script"); !w.ok()) return ctx.fail(w.error());
    ctx.out << "wrote " << args.r_script << " (R cross-check of the " << spec.dv << " ANOVA)\n";
  }
#endif
  return 0;
}

}  // namespace

void add_study_commands(CLI::App& app, Context& ctx) {
  auto* study = app.add_subcommand("study", "Create and manage a study database");
  study->require_subcommand(1);

  auto init_args = std::make_shared<InitArgs>();
  auto* init = study->add_subcommand("init", "Create a study database and its sealed allocation sequence from a protocol");
  init->add_option("--protocol", init_args->protocol, "Protocol JSON file")->required();
  init->add_option("--db", init_args->db, "Database file to create (must not exist)")->required();
  init->callback([init_args, &ctx] { run_init(*init_args, ctx); });

  auto enroll_args = std::make_shared<EnrollArgs>();
  auto* enroll = study->add_subcommand("enroll", "Enroll a participant: prints a random code and the revealed arm");
  enroll->add_option("--db", enroll_args->db, "Study database")->required();
  enroll->add_option("--gender", enroll_args->gender, "F, M or X")->required();
  enroll->add_option("--age", enroll_args->age, "Age in years (required when the protocol stratifies by age band)");
  enroll->callback([enroll_args, &ctx] { run_enroll(*enroll_args, ctx); });

  auto status_args = std::make_shared<DbArgs>();
  auto* status = study->add_subcommand("status", "CONSORT-style flow per arm, withdrawals and interrupted sessions");
  status->add_option("--db", status_args->db, "Study database")->required();
  status->callback([status_args, &ctx] { run_status(*status_args, ctx); });

  auto withdraw_args = std::make_shared<WithdrawArgs>();
  auto* withdraw = study->add_subcommand("withdraw", "Record a participant's withdrawal (their data stays)");
  withdraw->add_option("--db", withdraw_args->db, "Study database")->required();
  withdraw->add_option("--participant", withdraw_args->participant, "Participant code")->required();
  withdraw->add_option("--reason", withdraw_args->reason, "Reason, stored verbatim")->required();
  withdraw->callback([withdraw_args, &ctx] { run_withdraw(*withdraw_args, ctx); });

  auto correct_args = std::make_shared<CorrectArgs>();
  auto* correct = study->add_subcommand(
      "correct", "Append an audited correction of a stored value (the original stays; exports show the correction)");
  correct->add_option("--db", correct_args->db, "Study database")->required();
  correct->add_option("--table", correct_args->table, study::kCorrectableTables)->required();
  correct->add_option("--row", correct_args->row, "CODE (participant), CODE/TASK/TRIAL_INDEX (trial_metric) or CODE/TASK/INSTRUMENT (questionnaire_response)")
      ->required();
  correct->add_option("--column", correct_args->columns, "Column to correct (repeat with --value to change several cells of the row together)")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  correct->add_option("--value", correct_args->values, "New value of the matching --column")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  correct->add_option("--reason", correct_args->reason, "Why, stored verbatim in the correction and the audit trail")->required();
  correct->callback([correct_args, &ctx] { run_correct(*correct_args, ctx); });

  auto verify_args = std::make_shared<VerifyArgs>();
  auto* verify = study->add_subcommand(
      "verify", "Check the database's integrity, its row and audit hash chains, its corrections and the audited session records");
  verify->add_option("--db", verify_args->db, "Study database")->required();
  verify->add_option("--expect-head", verify_args->expect_head,
                     "A chain head noted earlier (`study status`); fails when the chain does not pass through it");
  verify->add_option("--export", verify_args->export_file,
                     "An export (or its provenance file); fails unless this database's audit log recorded exactly its bytes");
  verify->callback([verify_args, &ctx] { run_verify(*verify_args, ctx); });

  auto export_args = std::make_shared<ExportArgs>();
  auto* exp = study->add_subcommand("export", "Export the study data (csv, csv-wide, json, sav; telemetry-csv: one row per telemetry sample)");
  exp->add_option("--db", export_args->db, "Study database")->required();
  exp->add_option("--format", export_args->format, "csv | csv-wide | json | sav | telemetry-csv")->required();
  exp->add_option("--out", export_args->out, "Output file (written atomically; an existing file needs --force)")->required();
  exp->add_option("--provenance", export_args->provenance,
                  "File for the export's provenance (JSON: build, protocol and plan hashes, seed, chain head, devices; "
                  "required, so that every file written is one you named)");
  exp->add_option("--r-script", export_args->r_script,
                  "also write an R (afex/car) script reproducing the tct_s ANOVA from the CSV (--format csv)");
  exp->add_flag("--force", export_args->force, "replace existing output files");
  exp->callback([export_args, &ctx] { run_export(*export_args, ctx); });

  add_preregistration_command(*study, ctx);
}

}  // namespace heritage::cli
