#pragma once
// A set of element ids that empties in O(1): each element remembers the epoch it was added in.
// The conquests run once per LOD over a mesh whose id range stays as large as the input while
// the live mesh shrinks; clearing per-element arrays each time would cost O(input) per LOD, so
// they use this instead and every pass costs only what it visits.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "large_array.hpp"

namespace pmc::codec {

class StampSet {
  public:
    // Empties the set and makes room for ids below `size`.
    void reset(std::size_t size) {
        if (m_marks.size() < size)
            m_marks.resize(size + size / 4, 0);
        if (++m_epoch == 0) {
            std::fill(m_marks.begin(), m_marks.end(), 0);
            m_epoch = 1;
        }
    }
    // Grows without emptying (the decoder adds elements while a set is live).
    void grow(std::size_t size) {
        if (m_marks.size() < size)
            m_marks.resize(size + size / 4, 0);
    }
    bool contains(std::size_t i) const { return m_marks[i] == m_epoch; }
    void insert(std::size_t i) { m_marks[i] = m_epoch; }

  private:
    LargeVector<std::uint32_t> m_marks;
    std::uint32_t m_epoch = 0;
};

}  // namespace pmc::codec
