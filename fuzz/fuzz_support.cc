#include "fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>

#include "engine/config/input_file.h"
#include "engine/core/errors.h"

namespace quadsim::fuzz {
namespace fs = std::filesystem;
namespace {

void removeScratch() {
  std::error_code ec;
  fs::remove_all(scratchDir(), ec);
}

}  // namespace

size_t maxFileInputBytes() { return static_cast<size_t>(kMaxYamlFileBytes); }

const std::string& scratchDir() {
  // Never destroyed: removeScratch() runs at exit, after static objects may be gone.
  static const std::string* const dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path base = tmp != nullptr && *tmp != '\0' ? fs::path(tmp) : fs::path("/tmp");
    const fs::path d = base / ("quadsim-fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    auto* kept = new std::string(d.string());
    std::atexit(removeScratch);
    return kept;
  }();
  return *dir;
}

std::string writeScratchFile(const std::string& name, const uint8_t* data, size_t size) {
  const fs::path p = fs::path(scratchDir()) / name;
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) defect("fuzz_support", "cannot write the scratch file " + p.string());
  return p.string();
}

void defect(std::string_view target, const std::string& what) {
  std::fprintf(stderr, "fuzz defect in %.*s: %s\n", static_cast<int>(target.size()), target.data(),
               what.c_str());
  std::fflush(stderr);
  std::abort();
}

void require(bool ok, std::string_view target, const std::string& what) {
  if (!ok) defect(target, what);
}

void expectOnlyInputErrors(std::string_view target, Location rule, const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    const std::string what = e.what();
    const std::string quoted = "InputError \"" + what + "\"";
    require(!e.file().empty(), target, quoted + " names no file");
    require(what.rfind(e.file(), 0) == 0, target, quoted + " does not start with its file");
    const bool has_line = e.line() > 0 && what.compare(e.file().size(), 1, ":") == 0;
    // A --set assignment has no line: it is named by its key, or (an empty or key-less
    // assignment) by the option itself.
    const bool located = rule == Location::kFileAndLine
                             ? has_line
                             : has_line || !e.key().empty() || e.file() == "--set";
    require(located, target,
            quoted + (rule == Location::kFileAndLine ? " has no line" : " has neither a line nor a key"));
  } catch (const std::exception& e) {
    defect(target, std::string("exception other than InputError: ") + e.what());
  } catch (...) {
    defect(target, "a thrown value that is not a std::exception");
  }
}

}  // namespace quadsim::fuzz
