// Registers `heritage bench`: lists and runs the Google Benchmark programs
// built beside the executable (build/<preset>/bench/). Each one sweeps an
// accuracy knob against its time cost; arguments after the name go to it.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <vector>

#include "study/cli/commands.hpp"

namespace heritage::cli {

namespace {

std::filesystem::path bench_dir() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::current_path() : self.parent_path()) / "bench";
}

std::vector<std::string> list_benchmarks(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && ::access(e.path().c_str(), X_OK) == 0) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

struct BenchArgs {
  std::string name;
  std::vector<std::string> passthrough;
};

int run_bench(const BenchArgs& args, Context& ctx) {
  const auto dir = bench_dir();
  const auto names = list_benchmarks(dir);
  if (names.empty())
    return ctx.fail(common::failure(dir.string(), "",
                                    "no benchmark programs built here; build the release preset "
                                    "(cmake --build --preset release --target benchmarks)"));
  if (args.name.empty()) {
    ctx.out << "benchmarks in " << dir.string() << ":\n";
    for (const auto& n : names) ctx.out << "  " << n << '\n';
    ctx.out << "run one with: heritage bench NAME [-- --benchmark_filter=...]\n";
    return 0;
  }
  if (std::find(names.begin(), names.end(), args.name) == names.end())
    return ctx.fail(common::bad_input("NAME", "", "no benchmark named '" + args.name + "' (heritage bench lists them)"));
  const std::string path = (dir / args.name).string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(path.c_str()));
  for (const auto& a : args.passthrough) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ctx.out.flush();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) < 0) return ctx.fail(common::failure(path, "", "cannot start the benchmark"));
  ctx.exit_code = WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
  return ctx.exit_code;
}

}  // namespace

void add_bench_commands(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<BenchArgs>();
  auto* bench = app.add_subcommand("bench", "List or run the benchmark programs (accuracy knob vs time)");
  bench->add_option("name", args->name, "Benchmark program to run (omit to list them)");
  bench->add_option("args", args->passthrough, "Arguments passed to the benchmark (after --)");
  bench->callback([args, &ctx] { run_bench(*args, ctx); });
}

}  // namespace heritage::cli
