// An input file by name; see plumb/input_file.hpp.
#include "plumb/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "plumb/error.hpp"

namespace plumb {

Input::Input(const std::string& path) : name_(path) {
  if (path.empty()) throw DataError("''", 0, "an empty file name: name the input, or give - for standard input");
  if (path == "-") {
    in_ = &std::cin;
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw DataError(path, 0, "is a directory, expected a file");
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) throw DataError(path, 0, "cannot open for reading");
  owned_ = std::move(file);
  in_ = owned_.get();
}

std::string read_whole(const std::string& path) {
  Input in(path);
  std::ostringstream text;
  text << in.stream().rdbuf();
  if (in.stream().bad()) throw DataError(path, 0, "read error");
  return text.str();
}

}  // namespace plumb
