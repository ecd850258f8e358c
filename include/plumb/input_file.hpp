// plumb/input_file.hpp - an input file by name: "-" is standard input; a
// directory, an empty name or a file that cannot be opened is a DataError
// naming it.
#pragma once

#include <istream>
#include <memory>
#include <string>

namespace plumb {

/// Opens `path` for reading ("-" = standard input) and keeps the stream.
class Input {
 public:
  explicit Input(const std::string& path);
  std::istream& stream() noexcept { return *in_; }
  const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
  std::unique_ptr<std::istream> owned_;
  std::istream* in_ = nullptr;
};

/// The whole content of `path` ("-" = standard input); DataError when it
/// cannot be read.
std::string read_whole(const std::string& path);

}  // namespace plumb
