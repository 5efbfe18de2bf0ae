// Registers `heritage bench`: lists and runs the Google Benchmark programs
// built beside the executable (build/<preset>/bench/). Each one sweeps an
// accuracy knob against its time cost; arguments after the name go to it.
//
// `heritage bench report --out docs/accuracy-vs-time.md` runs every knob's
// benchmark (study/benchreport's catalogue) with --benchmark_out in JSON and
// writes one markdown report and one SVG per knob, in the folder named after
// the report (docs/accuracy-vs-time/<knob>.svg). A knob whose program is not
// built, fails (e.g. no GL) or reports nothing is listed as not measured, with
// the reason. The files are written atomically (a temporary, then rename);
// an existing report is replaced only with --force (its SVG folder belongs to
// it and is rewritten with it). Bad input (exit 2, nothing written): an
// unknown --knob, --out not ending in .md, its folder missing, an existing
// report without --force.
#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "common/output_file.hpp"
#include "study/cli/commands.hpp"
#ifdef HERITAGE_HAVE_ANALYSIS
#include "study/benchreport/report.hpp"
#endif

namespace heritage::cli {

namespace {

std::filesystem::path default_bench_dir() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::current_path() : self.parent_path()) / "bench";
}

bool is_program(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::vector<std::string> list_benchmarks(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (is_program(e.path())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `path args...` with stdout and stderr to `log` (when non-empty); its wait status, or -1 when it
// could not be started.
int spawn(const std::string& path, const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(path.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!log.empty()) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) ::_exit(126);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) < 0) return -1;
  return status;
}

struct BenchArgs {
  std::string name;
  std::vector<std::string> passthrough;
};

int run_bench(const BenchArgs& args, Context& ctx) {
  const auto dir = default_bench_dir();
  const auto names = list_benchmarks(dir);
  if (names.empty())
    return ctx.fail(common::failure(dir.string(), "",
                                    "no benchmark programs built here; build the release preset "
                                    "(cmake --build --preset release --target benchmarks)"));
  if (args.name.empty()) {
    ctx.out << "benchmarks in " << dir.string() << ":\n";
    for (const auto& n : names) ctx.out << "  " << n << '\n';
    ctx.out << "run one with: heritage bench NAME [-- --benchmark_filter=...]\n"
            << "the accuracy-against-time report of every knob: heritage bench report --out FILE.md\n";
    return 0;
  }
  if (std::find(names.begin(), names.end(), args.name) == names.end())
    return ctx.fail(common::bad_input("NAME", "", "no benchmark named '" + args.name + "' (heritage bench lists them)"));
  const std::string path = (dir / args.name).string();
  ctx.out.flush();
  const int status = spawn(path, args.passthrough, "");
  if (status < 0) return ctx.fail(common::failure(path, "", "cannot start the benchmark"));
  ctx.exit_code = WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
  return ctx.exit_code;
}

#ifdef HERITAGE_HAVE_ANALYSIS
namespace br = study::benchreport;

struct ReportArgs {
  std::string out;
  bool force = false;
  std::vector<std::string> knobs;  // empty: all
  std::string bench_dir;           // empty: beside the executable
};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

// The value of the first "prefix...: value" line of p (e.g. /proc/cpuinfo's model name).
std::string field_value(const std::filesystem::path& p, const std::string& prefix) {
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "";
}

std::string loadavg() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f, %.2f, %.2f", a, b, c);
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string machine() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string cpu = field_value("/proc/cpuinfo", "model name");
  return std::string(host) + ", " + (cpu.empty() ? "unknown CPU" : cpu) + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

// Runs one knob's program into `scratch`; fills run.points or run.failure.
void measure(const std::filesystem::path& dir, const std::filesystem::path& scratch, br::KnobRun& run, Context& ctx) {
  const auto program = dir / run.spec.program;
  if (!is_program(program)) {
    std::error_code ec;
    const auto rel = std::filesystem::relative(dir, std::filesystem::current_path(), ec);  // the report names no home folder
    const std::string where = !ec && !rel.empty() && *rel.begin() != ".." ? rel.string() : dir.string();
    run.failure = "`" + run.spec.program + "` is not built in " + where +
                  " (build the release preset's benchmarks; the render benchmarks need the renderer and GL)";
    return;
  }
  const auto json = scratch / (run.spec.id + ".json"), log = scratch / (run.spec.id + ".log");
  ctx.out << "measuring " << run.spec.id << ": " << program.string() << " --benchmark_filter='" << run.spec.filter << "'\n";
  ctx.out.flush();
  const int status = spawn(program.string(),
                           {"--benchmark_filter=" + run.spec.filter, "--benchmark_out=" + json.string(),
                            "--benchmark_out_format=json"},
                           log.string());
  if (status < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = status < 0             ? "could not be started"
                            : WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                  : "exited with status " + std::to_string(WEXITSTATUS(status));
    const std::string said = last_line(read_text(log));
    run.failure = "`" + run.spec.program + "` " + why + (said.empty() ? "" : " (it said: " + said + ")");
    return;
  }
  const auto s = br::read_benchmark_json(read_text(json), json.filename().string(), run);
  if (!s.ok()) {
    run.points.clear();
    run.failure = "its JSON output could not be read: " + s.error().message();
  }
}

// Writes text to path through a temporary beside it and a rename.
common::Status write_atomically(const std::filesystem::path& path, const std::string& text) {
  return common::write_output_file(path, text, /*replace=*/true);
}

int run_report(const ReportArgs& a, Context& ctx) {
  std::vector<br::KnobRun> runs;
  for (const auto& spec : br::knob_catalogue())
    if (a.knobs.empty() || std::find(a.knobs.begin(), a.knobs.end(), spec.id) != a.knobs.end()) runs.push_back({spec, {}, {}});
  for (const auto& k : a.knobs)
    if (std::none_of(runs.begin(), runs.end(), [&](const br::KnobRun& r) { return r.spec.id == k; })) {
      std::string known;
      for (const auto& s : br::knob_catalogue()) known += (known.empty() ? "" : ", ") + s.id;
      return ctx.fail(common::bad_input("--knob", "", "no knob named '" + k + "' (knobs: " + known + ")"));
    }
  const std::filesystem::path out(a.out);
  if (out.extension() != ".md") return ctx.fail(common::bad_input("--out", "", "'" + a.out + "' does not end in .md"));
  const auto folder = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    return ctx.fail(common::bad_input("--out", "", "folder '" + folder.string() + "' does not exist"));
  if (std::filesystem::exists(out, ec) && !a.force)
    return ctx.fail(common::bad_input("--out", "", "'" + a.out + "' exists; use --force to replace it"));
  const std::filesystem::path dir = a.bench_dir.empty() ? default_bench_dir() : std::filesystem::path(a.bench_dir);
  if (list_benchmarks(dir).empty())
    return ctx.fail(common::failure(dir.string(), "",
                                    "no benchmark programs built here; build the release preset "
                                    "(cmake --build --preset release --target benchmarks)"));

  br::ReportContext context;
  context.command = "heritage bench report --out " + a.out;
  for (const auto& k : a.knobs) context.command += " --knob " + k;
  if (a.force) context.command += " --force";
  context.machine = machine();
  context.date_utc = utc_now();
  const std::string load_before = loadavg();
  const auto scratch = std::filesystem::temp_directory_path() / ("heritage-bench-report-" + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch, ec);
  if (ec) return ctx.fail(common::failure(scratch.string(), "", "cannot create: " + ec.message()));
  for (auto& run : runs) {
    measure(dir, scratch, run, ctx);
    if (!run.failure.empty()) ctx.out << "  not measured: " << run.failure << '\n';
  }
  std::filesystem::remove_all(scratch, ec);
  context.load = "before " + load_before + "; after " + loadavg();
  const auto svg_dir = folder / out.stem();
  context.svg_folder = out.stem().string();

  std::vector<std::pair<std::filesystem::path, std::string>> files;  // rendered first, then written
  for (const auto& run : runs) {
    if (!run.failure.empty()) continue;
    std::ostringstream svg;
    const auto s = br::write_knob_svg(svg, run);
    if (!s.ok()) return ctx.fail(s.error());
    files.emplace_back(svg_dir / (run.spec.id + ".svg"), svg.str());
  }
  std::ostringstream md;
  br::write_report_markdown(md, context, runs);
  files.emplace_back(out, md.str());  // last: the report appears once its plots are there
  std::filesystem::create_directories(svg_dir, ec);
  if (ec) return ctx.fail(common::failure(svg_dir.string(), "", "cannot create: " + ec.message()));
  for (const auto& [path, text] : files) {
    const auto s = write_atomically(path, text);
    if (!s.ok()) return ctx.fail(s.error());
    ctx.out << "wrote " << path.string() << '\n';
  }
  return 0;
}
#endif

}  // namespace

void add_bench_commands(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<BenchArgs>();
  auto* bench = app.add_subcommand("bench", "List or run the benchmark programs (accuracy knob vs time)");
  bench->add_option("name", args->name, "Benchmark program to run (omit to list them)");
  bench->add_option("args", args->passthrough, "Arguments passed to the benchmark (after --)");
#ifdef HERITAGE_HAVE_ANALYSIS
  auto report_args = std::make_shared<ReportArgs>();
  auto* report = bench->add_subcommand(
      "report", "Run every accuracy knob's benchmark and write the accuracy-against-time report (markdown + one SVG per knob)");
  report->add_option("--out", report_args->out, "Report file, FILE.md; the SVGs go to the folder FILE/ beside it")->required();
  report->add_flag("--force", report_args->force, "Replace an existing report (and its SVGs)");
  report->add_option("--knob", report_args->knobs, "Only these knobs (repeatable; default: all)");
  report->add_option("--bench-dir", report_args->bench_dir, "Folder of the benchmark programs (default: bench/ beside heritage)");
  report->callback([report_args, &ctx] { run_report(*report_args, ctx); });
  bench->callback([args, report, &ctx] {
    if (!report->parsed()) run_bench(*args, ctx);
  });
#else
  bench->callback([args, &ctx] { run_bench(*args, ctx); });
#endif
}

}  // namespace heritage::cli
