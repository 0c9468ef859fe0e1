#include <dlfcn.h>
#include <link.h>
#include <unistd.h>

#include <string>

#include "isokit/error.hpp"
#include "isokit/version.hpp"
#include "openmesh_plugin.hpp"

namespace isokit {

namespace {

// The folder of the program or shared object this code is linked into: the isokit command, a
// test, the Python module. The main program's link-map name is empty; the kernel knows its path.
std::string own_folder() {
    Dl_info info{};
    link_map* map = nullptr;
    std::string path;
    if (dladdr1(reinterpret_cast<void*>(&own_folder), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) && map &&
        map->l_name && *map->l_name)
        path = map->l_name;
    else {
        char buf[4096];
        const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
        if (n > 0) path.assign(buf, static_cast<std::size_t>(n));
    }
    const std::size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

const OpenMeshPlugin* load(std::string& where, std::string& why) {
    // From a program in bin/ (or build/<folder>/), from the Python module in lib/pythonX.Y/dist-packages,
    // then the configured install directory.
    const std::string folder = own_folder();
    const std::string candidates[] = {folder + "/" ISOKIT_PLUGIN_RELATIVE_DIR "/" + kOpenMeshPluginFile,
                                      folder + "/" ISOKIT_PLUGIN_FROM_PYTHON_DIR "/" + kOpenMeshPluginFile,
                                      std::string(ISOKIT_PLUGIN_INSTALL_DIR "/") + kOpenMeshPluginFile};
    for (const std::string& file : candidates) {
        where += (where.empty() ? "" : ", ") + file;
        void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* e = dlerror();
            // A file that is there but does not load says more than one that is missing.
            if (why.empty() || (e && !std::string(e).ends_with("No such file or directory"))) why = e ? e : "";
            continue;
        }
        using Entry = const OpenMeshPlugin* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, kOpenMeshPluginEntry));
        const OpenMeshPlugin* plugin = entry ? entry() : nullptr;
        if (plugin && std::string(plugin->version) == version && plugin->layout == openmesh_plugin_layout())
            return plugin;
        why = file + " is not the plug-in of this isokit build (" + version + ")";
    }
    return nullptr;
}

}  // namespace

const OpenMeshPlugin& openmesh_plugin(const std::string& needed_by) {
    static std::string where, why;
    static const OpenMeshPlugin* const plugin = load(where, why);
    if (!plugin)
        throw Error(needed_by + " needs isokit's OpenMesh plug-in, which did not load (looked at " + where +
                    "): " + why + "; the plug-in is built and installed with isokit and needs Debian's libopenmesh9");
    return *plugin;
}

}  // namespace isokit
