#include "embree_library.hpp"

#include <dlfcn.h>

#include <string>

#include "isokit/error.hpp"

namespace isokit::render {

namespace {

#ifdef ISOKIT_EMBREE_LINKED
// Sanitizer builds (render/CMakeLists.txt): the linked functions.
EmbreeLibrary load() {
    EmbreeLibrary lib;
#define ISOKIT_EMBREE_BIND(name) lib.name = &::name;
    ISOKIT_EMBREE_FUNCTIONS(ISOKIT_EMBREE_BIND)
#undef ISOKIT_EMBREE_BIND
    return lib;
}
#else
// The soname first (where the system's loader would look), then the file the build found, for an
// Embree installed outside the loader's path.
void* open_embree() {
    if (void* h = dlopen(ISOKIT_EMBREE_SONAME, RTLD_NOW | RTLD_LOCAL)) return h;
    const std::string first = dlerror();
    if (void* h = dlopen(ISOKIT_EMBREE_FILE, RTLD_NOW | RTLD_LOCAL)) return h;
    throw Error(std::string("embree: cannot load the ray tracing library (") + first +
                "); rendering needs Embree 3 (Debian: libembree3-3)");
}

EmbreeLibrary load() {
    void* handle = open_embree();
    EmbreeLibrary lib;
    const auto bind = [&](auto& slot, const char* name) {
        void* f = dlsym(handle, name);
        if (!f)
            throw Error(std::string("embree: ") + ISOKIT_EMBREE_SONAME + " has no " + name +
                        "; isokit needs Embree 3.13");
        slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(f);
    };
#define ISOKIT_EMBREE_BIND(name) bind(lib.name, #name);
    ISOKIT_EMBREE_FUNCTIONS(ISOKIT_EMBREE_BIND)
#undef ISOKIT_EMBREE_BIND
    return lib;
}

#endif

}  // namespace

const EmbreeLibrary& embree_library() {
    static const EmbreeLibrary library = load();
    return library;
}

}  // namespace isokit::render
