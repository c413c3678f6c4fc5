#include "engine/output_file.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "engine/errors.h"

namespace quadsim {

OutputFile::OutputFile(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (file_ == nullptr)
    throw RuntimeFailure("cannot write " + tmp_path_ + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void OutputFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw RuntimeFailure("cannot write " + tmp_path_ + ": " + std::strerror(errno));
}

void OutputFile::commit() {
  QUADSIM_DEMAND(file_ != nullptr);
  const bool ok = std::fflush(file_) == 0;
  const int close_rc = std::fclose(file_);
  file_ = nullptr;
  if (!ok || close_rc != 0) {
    std::remove(tmp_path_.c_str());
    throw RuntimeFailure("cannot write " + tmp_path_ + ": " + std::strerror(errno));
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
    throw RuntimeFailure("cannot rename " + tmp_path_ + " to " + path_ + ": " +
                         std::strerror(errno));
}

void CsvRow::separator() {
  if (!text_.empty()) text_ += ',';
}

CsvRow& CsvRow::add(double value, int decimals) {
  separator();
  if (!std::isfinite(value)) {
    text_ += std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    return *this;
  }
  if (value == 0) value = 0;  // no "-0.000000"
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  if (res.ec != std::errc()) {
    res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific, decimals);
  }
  // A value that rounds to zero prints as "-0.000..." for tiny negatives: drop the sign.
  std::string_view s(buf, res.ptr - buf);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string_view::npos)
    s.remove_prefix(1);
  text_ += s;
  return *this;
}

CsvRow& CsvRow::add(std::string_view field) {
  separator();
  if (field.find_first_of(",\"\n") == std::string_view::npos) {
    text_ += field;
    return *this;
  }
  text_ += '"';
  for (char c : field) {
    if (c == '"') text_ += '"';
    text_ += c;
  }
  text_ += '"';
  return *this;
}

const std::string& CsvRow::finish() {
  text_ += '\n';
  return text_;
}

}  // namespace quadsim
