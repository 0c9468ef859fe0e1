#pragma once
// Private: Embree's entry points, bound when the first Device is made instead of when the program
// starts. Every isokit command carries the renderer, but most of them (extract, points, bake, merge)
// never trace a ray; linking libembree3 made each of them map and relocate its 44 MB and run its
// static initialisers: ~3.5 ms of start-up and 1.5 MiB resident in every process (issue 16).
// The table lists exactly the functions isokit calls; Embree's inline helpers
// (rtcInitIntersectContext) stay inline.
#include <embree3/rtcore.h>

namespace isokit::render {

// clang-format off
#define ISOKIT_EMBREE_FUNCTIONS(X)                                                                 \
    X(rtcNewDevice) X(rtcReleaseDevice) X(rtcGetDeviceError) X(rtcSetDeviceErrorFunction)          \
    X(rtcNewScene) X(rtcReleaseScene) X(rtcSetSceneBuildQuality) X(rtcSetSceneFlags)              \
    X(rtcCommitScene) X(rtcNewGeometry) X(rtcReleaseGeometry) X(rtcSetGeometryBuildQuality)       \
    X(rtcSetSharedGeometryBuffer) X(rtcCommitGeometry) X(rtcAttachGeometryByID)                   \
    X(rtcIntersect1) X(rtcOccluded1)
// clang-format on

struct EmbreeLibrary {
#define ISOKIT_EMBREE_MEMBER(name) decltype(&::name) name = nullptr;
    ISOKIT_EMBREE_FUNCTIONS(ISOKIT_EMBREE_MEMBER)
#undef ISOKIT_EMBREE_MEMBER
};

// The library, loaded on the first call (thread-safe) and kept for the process's life, as a linked
// library would be. Throws Error naming the library and the loader's message if it is missing
// or lacks a function.
const EmbreeLibrary& embree_library();

}  // namespace isokit::render
