// The study database opener (study/store) given a corrupted file. At start
// the target makes a small valid study database (pilot-small.json, two
// simulated participants, telemetry at 1 Hz, so every table has rows). Each
// input is a list of patches to a copy of it:
//   byte 0          flags: bit 0 open read-only (status, verify, export) or
//                   read-write (enroll, session: the migration path);
//                   bit 1 truncate the file first, to a fraction given by
//                   the next two bytes (big-endian, of 65536)
//   then, repeated  3 bytes offset (big-endian, modulo the file's size),
//                   1 byte length, that many bytes written there
// The copy is opened as the CLI opens it (store::open_study: integrity check,
// schema version, migrations), then read as status, verify and export read
// it. Every step must succeed or refuse with one line; none may crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common/log.hpp"
#include "fuzz/fuzz_support.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/export/export.hpp"
#include "study/participants/simulate.hpp"
#include "study/store/audit.hpp"
#include "study/store/study_store.hpp"

namespace {

namespace fs = std::filesystem;
using namespace heritage;
namespace store = heritage::study::store;

struct Seed {
  fs::path dir;       // private scratch folder
  std::string bytes;  // the valid database
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch_dir;  // removed at exit

Seed make_seed() {
  Seed seed;
  std::string tmpl = (fs::temp_directory_path() / "heritage-fuzz-db-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) fuzz::violated("a scratch folder can be made", tmpl);
  seed.dir = scratch_dir = tmpl;
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(scratch_dir, ec);
  });
  // pilot-small.json with telemetry at 1 Hz, so that the database stays
  // small (a few hundred KiB) and each input costs little to write and check.
  auto protocol = nlohmann::json::parse(read_file(HERITAGE_SOURCE_DIR "/protocols/pilot-small.json"));
  protocol["telemetry"]["rate_Hz"] = 1;
  for (auto& task : protocol["tasks"])
    task["scene"] = HERITAGE_SOURCE_DIR "/protocols/" + task["scene"].get<std::string>();
  study::participants::SimulateOptions options;
  options.protocol_path = seed.dir / "pilot.json";
  std::ofstream(options.protocol_path) << protocol.dump(2);
  options.db_path = seed.dir / "seed.db";
  options.participants = 2;
  options.seed = 7;
  common::Log log([](const common::LogRecord&) {});
  auto report = study::participants::simulate_study(options, log);
  if (!report.ok()) fuzz::violated("the seed database can be made", report.error().message());
  seed.bytes = read_file(options.db_path);
  if (seed.bytes.empty()) fuzz::violated("the seed database has bytes", options.db_path.string());
  return seed;
}

const Seed& seed() {
  static const Seed s = make_seed();
  return s;
}

void remove_database(const fs::path& db) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(db.string() + suffix, ec);
}

// What the read-only commands do after opening: verify the audit chain,
// load the sealed protocol, load everything an export writes.
void read_like_the_cli(store::Database& db) {
  auto chain = store::verify_audit(db);
  if (!chain.ok()) fuzz::expect_clean_refusal(chain.error());
  auto protocol = study::study_protocol(db);
  if (!protocol.ok()) fuzz::expect_clean_refusal(protocol.error());
  auto data = study::load_export_data(db);
  if (!data.ok()) fuzz::expect_clean_refusal(data.error());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)seed();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Seed& s = seed();
  std::string bytes = s.bytes;
  std::size_t at = 0;
  const std::uint8_t flags = size > 0 ? data[at++] : 0;
  const bool read_only = flags & 1;
  if ((flags & 2) && at + 2 <= size) {
    const std::size_t fraction = (std::size_t{data[at]} << 8) | data[at + 1];
    at += 2;
    bytes.resize(bytes.size() * fraction / 65536);
  }
  while (at + 4 <= size && !bytes.empty()) {
    const std::size_t offset = ((std::size_t{data[at]} << 16) | (std::size_t{data[at + 1]} << 8) | data[at + 2]) %
                               bytes.size();
    std::size_t length = data[at + 3];
    at += 4;
    if (length > size - at) length = size - at;
    if (offset + length > bytes.size()) bytes.resize(offset + length);
    bytes.replace(offset, length, reinterpret_cast<const char*>(data + at), length);
    at += length;
  }

  const fs::path db_path = s.dir / "input.db";
  remove_database(db_path);
  {
    std::ofstream out(db_path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  {
    auto db = store::open_study(db_path, read_only);
    if (!db.ok()) {
      fuzz::expect_clean_refusal(db.error(), db_path.string());
    } else {
      read_like_the_cli(*db);
    }
  }
  remove_database(db_path);
  return 0;
}
