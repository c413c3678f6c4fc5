#include "render/snapshot.h"

#include <filesystem>

namespace quadsim {
namespace fs = std::filesystem;

SnapshotSpec parseSnapshot(const ConfigNode& n) {
  n.expectMap({"camera", "file", "size", "trail", "overlay", "shadow"});
  SnapshotSpec s;
  if (n.has("camera")) s.camera = parseCamera(n.get("camera"));
  const ConfigNode file = n.require("file");
  s.file = file.asString();
  const fs::path p(s.file);
  if (p.extension() != ".png") file.fail("expected a .png file name, got \"" + s.file + "\"");
  if (p.is_absolute()) file.fail("must be relative to the run folder, got \"" + s.file + "\"");
  for (const auto& part : p) {
    const std::string name = part.string();
    if (name == "..") file.fail("must stay inside the run folder, got \"" + s.file + "\"");
    // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
    if (name.size() > kMaxFileNameBytes) {
      std::string problem = "\"";
      problem.append(name, 0, 16).append("...\" is ").append(std::to_string(name.size()));
      problem.append(" bytes long, more than the ").append(std::to_string(kMaxFileNameBytes));
      file.fail(problem.append(" a file name may have"));
    }
    for (const char c : name)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        file.fail(std::string("holds a control character: expected a plain file name, got \"").append(s.file).append("\""));
  }
  s.file = p.lexically_normal().string();  // "./a.png" and "a.png" are one file
  if (n.has("size")) {
    const ConfigNode size = n.get("size");
    const std::vector<double> wh = size.asDoubles();
    if (wh.size() != 2) size.fail("expected [width, height] in pixels");
    for (size_t i = 0; i < 2; ++i) {
      size[i].inRange(16, 4096);
      if (wh[i] != static_cast<int>(wh[i])) size[i].fail("expected a whole number of pixels");
    }
    s.width = static_cast<int>(wh[0]);
    s.height = static_cast<int>(wh[1]);
  }
  s.trail = n.getBool("trail", true);
  s.overlay = n.getBool("overlay", true);
  s.shadow = n.getBool("shadow", true);
  return s;
}

}  // namespace quadsim
