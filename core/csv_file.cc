#include "core/csv_file.h"

#include <stdexcept>

namespace amaius {

CsvFile::CsvFile(const std::filesystem::path& path, std::string_view header) : path_(path), file_(path) {
  if (!file_) throw std::runtime_error("cannot create " + path.string());
  file_ << header << '\n';
}

void CsvFile::Close() {
  file_.flush();
  if (!file_) throw std::runtime_error("writing " + path_.string() + " failed (disk full?)");
  file_.close();
}

}  // namespace amaius
