#include "selection_table.hpp"

#include <algorithm>
#include <numbers>

namespace isokit::risk_detail {

SelectionTable::SelectionTable() {
    for (int i = 0; i < kEntries; ++i) table_[static_cast<std::size_t>(i)] = k_at(std::pow(10.0, kLogMin + kStep * i));
}

}  // namespace isokit::risk_detail
