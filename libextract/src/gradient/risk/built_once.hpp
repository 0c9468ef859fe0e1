#pragma once
// Internal to libextract: the risk estimate's tables (mean angle, selection, box smoothing), each built once.

namespace isokit::risk_detail {

// A table built on first use and immutable after (the static's initialisation is thread-safe).
template <class Table>
const Table& built_once() {
    static const Table table;
    return table;
}

}  // namespace isokit::risk_detail
