#pragma once
// A set of element ids below a bound, as one bit per id. The conquests test and mark every
// element they meet once per LOD, and both sides renumber their mesh after every LOD
// (HalfedgeMesh::compact_numbered), so ids stay dense and the bound stays close to the live
// mesh size: emptying the set costs size / 64 word writes, nothing next to the pass that uses
// it. One bit per id keeps the set of a million-face mesh within the caches (a 32-bit stamp
// per id, as before, measured as the largest source of cache misses in the face conquest).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "large_array.hpp"

namespace pmc::codec {

class StampSet {
  public:
    // Empties the set and makes room for ids below `size`.
    void reset(std::size_t size) {
        std::fill(m_words.begin(), m_words.end(), 0);
        grow(size);
    }
    // Grows without emptying (the decoder adds elements while a set is live).
    void grow(std::size_t size) {
        const std::size_t words = (size + 63) / 64;
        if (m_words.size() < words)
            m_words.resize(words + words / 4, 0);
    }
    bool contains(std::size_t i) const { return (m_words[i >> 6] >> (i & 63)) & 1u; }
    void insert(std::size_t i) { m_words[i >> 6] |= std::uint64_t{1} << (i & 63); }

  private:
    LargeVector<std::uint64_t> m_words;
};

}  // namespace pmc::codec
