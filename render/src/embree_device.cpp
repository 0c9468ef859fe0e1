#include <embree3/rtcore.h>
// Placeholder until the renderer lands: proves Embree 3 links.
namespace isokit { int embree_version() { return RTC_VERSION; } }
