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

namespace {

// Writes v in decimal ending just before `end`, at least min_digits long (zero-padded), two
// digits per step; returns the first character.
char* writeDigits(unsigned long long v, int min_digits, char* end) {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char* p = end;
  while (v >= 100) {
    const unsigned pair = static_cast<unsigned>(v % 100);
    v /= 100;
    *--p = kPairs[2 * pair + 1];
    *--p = kPairs[2 * pair];
  }
  if (v >= 10) {
    *--p = kPairs[2 * v + 1];
    *--p = kPairs[2 * v];
  } else {
    *--p = static_cast<char>('0' + v);
  }
  while (end - p < min_digits) *--p = '0';
  return p;
}

}  // namespace

void CsvRow::separator() {
  if (!text_.empty()) text_ += ',';
}

CsvRow& CsvRow::add(double value, int decimals) {
  if (!std::isfinite(value)) {
    separator();
    text_ += std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    return *this;
  }
  static constexpr double kPow10[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  const double scaled = decimals >= 0 && decimals <= 9 ? value * kPow10[decimals] : 1e300;
  char buf[64];
  if (std::abs(scaled) < 9e15) {
    // Fast path: the value rounded to an integer count of 10^-decimals, printed with the
    // decimal point put back, in one local buffer (several times cheaper than to_chars with
    // a precision). Zero, and values rounding to it, print unsigned.
    // Rounded half away from zero, as llround, inline (scaled - trunc(scaled) is exact).
    long long units = static_cast<long long>(scaled);
    const double frac = scaled - static_cast<double>(units);
    if (frac >= 0.5) {
      ++units;
    } else if (frac <= -0.5) {
      --units;
    }
    const unsigned long long mag = units < 0 ? 0ULL - static_cast<unsigned long long>(units)
                                             : static_cast<unsigned long long>(units);
    char* end = buf + sizeof buf;
    // Every digit at once (at least one before the point), then the integer part moved one
    // place left to open the point: no division by a variable power of ten.
    char* p = writeDigits(mag, decimals + 1, end);
    if (decimals > 0) {
      const auto int_len = static_cast<size_t>((end - p) - decimals);
      std::memmove(p - 1, p, int_len);
      --p;
      p[int_len] = '.';
    }
    if (units < 0) *--p = '-';
    if (!text_.empty()) *--p = ',';  // the separator goes in with the number: one append
    text_.append(p, static_cast<size_t>(end - p));
    return *this;
  }
  separator();
  auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  if (res.ec != std::errc()) {
    res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific, decimals);
  }
  text_.append(buf, res.ptr - buf);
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
