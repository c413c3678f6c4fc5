#include "engine/output_file.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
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

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes the decimal digits of v ending just before `end`, two per step, at least one;
// returns the first character.
char* writeDigits(unsigned long long v, char* end) {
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
  return p;
}

// v split at 10^D: the integer part, and the fraction as exactly D digits in 32 bits.
template <unsigned D>
char* writeSplit(unsigned long long v, char* end) {
  constexpr unsigned long long kScale = [] {
    unsigned long long x = 1;
    for (unsigned i = 0; i < D; ++i) x *= 10;
    return x;
  }();
  const unsigned long long whole = v / kScale;  // a division by a constant: a multiply
  auto frac = static_cast<uint32_t>(v - whole * kScale);
  char* p = end;
  for (unsigned d = 0; d + 2 <= D; d += 2) {
    const uint32_t q = frac / 100;
    const uint32_t pair = frac - q * 100;
    frac = q;
    *--p = kPairs[2 * pair + 1];
    *--p = kPairs[2 * pair];
  }
  if constexpr (D % 2 == 1) *--p = static_cast<char>('0' + frac);
  *--p = '.';
  return writeDigits(whole, p);
}

// Writes v / 10^decimals with `decimals` (0..9) digits after the point, ending just before
// `end`: no division by a variable power of ten and no moving of digits.
char* writeFixed(unsigned long long v, int decimals, char* end) {
  switch (decimals) {
    case 1: return writeSplit<1>(v, end);
    case 2: return writeSplit<2>(v, end);
    case 3: return writeSplit<3>(v, end);
    case 4: return writeSplit<4>(v, end);
    case 5: return writeSplit<5>(v, end);
    case 6: return writeSplit<6>(v, end);
    case 7: return writeSplit<7>(v, end);
    case 8: return writeSplit<8>(v, end);
    case 9: return writeSplit<9>(v, end);
    default: return writeDigits(v, end);
  }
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
    // Fast path: the value rounded to an integer count of 10^-decimals, printed as its
    // integer and fraction digits in one local buffer (several times cheaper than to_chars
    // with a precision). Zero, and values rounding to it, print unsigned.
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
    char* p = writeFixed(mag, decimals, end);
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
