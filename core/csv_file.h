// A CSV file being written: the header first, rows after, and a Close that reports data that
// did not reach the disk.
#pragma once

#include <filesystem>
#include <fstream>
#include <string_view>

namespace amaius {

class CsvFile {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  CsvFile(const std::filesystem::path& path, std::string_view header);
  std::ofstream& stream() { return file_; }
  // Throws std::runtime_error when the data did not reach the file (disk full).
  void Close();

 private:
  std::filesystem::path path_;
  std::ofstream file_;
};

}  // namespace amaius
