#include "brigade/io/files.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <system_error>

#include <unistd.h>

#include "brigade/core/error.hpp"

namespace brigade::io {

std::string readFileBytes(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) failFile(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) failFile(path, "cannot open for reading (does it exist?)");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) failFile(path, "cannot determine the file size");
  if (static_cast<std::size_t>(size) > max_bytes) {
    failFile(path, "is {} bytes, more than the {} allowed", size, max_bytes);
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (in.gcount() != size) failFile(path, "read error");
  return bytes;
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp =
      path.string() + ".tmp" + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) failFile(path, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp);
      failFile(path, "write error (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    failFile(path, "cannot replace the file: {}", ec.message());
  }
}

std::string extensionOf(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace brigade::io
