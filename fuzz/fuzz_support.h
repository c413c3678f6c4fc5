// What the fuzz targets share (docs/fuzzing.md): a scratch folder for the parsers that read
// files by path, and the one definition of a defect. A defect aborts the process, which
// libFuzzer reports as a crash (and saves the input) and a replay run as a failed test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace quadsim::fuzz {

/// Largest input the targets of files take: the loader's own limit (kMaxYamlFileBytes,
/// 16 MiB). libFuzzer's -max_len stays far below it (tools/fuzz.sh).
size_t maxFileInputBytes();

/// A folder of this process's own, made on first use and removed at exit:
/// /tmp/quadsim-fuzz-<pid>.
const std::string& scratchDir();

/// Writes `data` to scratchDir()/`name` (sub-folders made as needed) and returns its path.
std::string writeScratchFile(const std::string& name, const uint8_t* data, size_t size);

/// Reports a defect of `target` on stderr ("fuzz defect in scenario: ...") and aborts.
[[noreturn]] void defect(std::string_view target, const std::string& what);

/// Aborts via defect() unless `ok`.
void require(bool ok, std::string_view target, const std::string& what);

/// How a file parser's refusal must read (engine/core/errors.h, STYLE.md 3).
enum class Location {
  kFileAndLine,       // "file:line: ...": every problem inside a file has a line
  kFileAndLineOrKey,  // a line, or (a value set with --set, no line) the key it names
};

/// Runs `parse`. Its one allowed refusal is InputError: the message must start with the
/// file it names and be located as `rule` says. Any other exception is a defect.
void expectOnlyInputErrors(std::string_view target, Location rule, const std::function<void()>& parse);

}  // namespace quadsim::fuzz
