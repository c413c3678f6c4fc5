#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/errors.h"
#include "render/render_plugin.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;

constexpr const char* kPluginFile = "libquadsim_render.so";

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("QUADSIM_RENDER_PLUGIN"); env != nullptr && *env != '\0')
    return {env};  // set: exactly this one
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((exe.parent_path() / kPluginFile).string());
  // Installed: <prefix>/bin/quadsim opens <prefix>/lib/quadsim/ (top CMakeLists.txt).
  const fs::path installed = exe.parent_path() / QUADSIM_RENDER_PLUGIN_FROM_EXE / kPluginFile;
  if (!ec) paths.push_back(installed.lexically_normal().string());
  paths.emplace_back(QUADSIM_RENDER_PLUGIN_BUILT);  // the build tree's copy
  return paths;
}

RenderPlugin* load() {
  std::string tried;
  for (const std::string& path : candidates()) {
    if (!fs::exists(path)) {
      tried.append("\n  ").append(path).append(": no such file");
      continue;
    }
    // RTLD_LOCAL: the plugin keeps its own copy of the engine code it uses.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      tried.append("\n  ").append(path).append(": ").append(dlerror());
      continue;
    }
    using Abi = const char* (*)();
    using Entry = RenderPlugin* (*)();
    auto abi = reinterpret_cast<Abi>(dlsym(handle, "quadsim_render_plugin_abi"));
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "quadsim_render_plugin"));
    if (abi == nullptr || entry == nullptr) {
      tried.append("\n  ").append(path).append(": not a quadsim renderer plugin");
      dlclose(handle);
      continue;
    }
    if (abi() != renderPluginAbi()) {
      tried.append("\n  ").append(path).append(": built from other sources (interface ").append(abi());
      tried.append(", quadsim has ").append(renderPluginAbi()).append(")");
      dlclose(handle);
      continue;
    }
    return entry();  // never closed: the plugin lives as long as the process
  }
  throw RuntimeFailure("cannot load the renderer (" + std::string(kPluginFile) + "); tried:" + tried);
}

}  // namespace

RenderPlugin& renderPlugin() {
  static std::once_flag once;
  static RenderPlugin* plugin = nullptr;
  std::call_once(once, [] { plugin = load(); });
  return *plugin;
}

}  // namespace quadsim
