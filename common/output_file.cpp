#include "common/output_file.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

namespace heritage::common {

std::filesystem::path temporary_sibling(const std::filesystem::path& out) {
  const auto parent = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  std::string name = ".";
  name += out.filename().string();
  name += ".writing-";
  name += std::to_string(::getpid());
  return parent / name;
}

Status check_output_path(const std::filesystem::path& out, bool replace, std::string_view flag) {
  std::error_code ec;
  const auto parent = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec))
    return bad_input(out.string(), std::string(flag), "folder '" + parent.string() + "' does not exist");
  if (!replace && std::filesystem::exists(out, ec))
    return bad_input(out.string(), std::string(flag), "the file exists; pass --force to replace it");
  if (std::filesystem::is_directory(out, ec)) return bad_input(out.string(), std::string(flag), "is a folder");
  return {};
}

Status write_temporary(const std::filesystem::path& tmp, std::string_view bytes, const std::filesystem::path& out) {
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (f) return {};
  }
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  return failure(out.string(), "", "cannot write the file");
}

Status write_output_file(const std::filesystem::path& out, std::string_view bytes, bool replace, std::string_view flag) {
  HERITAGE_TRY(check_output_path(out, replace, flag));
  const auto tmp = temporary_sibling(out);
  HERITAGE_TRY(write_temporary(tmp, bytes, out));
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return failure(out.string(), "", "cannot move the file into place: " + ec.message());
  }
  return {};
}

bool same_output_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(a, ea), cb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}

}  // namespace heritage::common
