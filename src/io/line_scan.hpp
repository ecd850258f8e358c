// Internal: the scans of the CSV block path (src/io/csv_blocks.cpp,
// src/io/block_stream.cpp) over 16 bytes at a time: a line's end and commas,
// and the line ends of a block.
//
// Written by hand on SSE2 (every x86-64 has it; elsewhere the same loops run
// byte by byte): the byte-at-a-time split and std::count were a quarter of
// the instructions of a `plumb correct` row, and no Debian library offers a
// scan for several bytes at once with the positions of one of them (simdcsv
// is not packaged; memchr finds one byte, not seven).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace plumb::scan {

/// A line of a block as scan_line finds it.
struct Line {
  std::size_t length = 0;  ///< without its '\n' and a '\r' before it
  std::size_t next = 0;    ///< offset of the next line (past the '\n'; the text's size at its end)
  unsigned commas = 0;     ///< the commas in the line (all of them, also beyond `cap`)
  /// No byte below '$' (blanks, quotes, '#', control characters) and none
  /// above 0x7f but the '\r' before the line end: the fields are the text
  /// between the commas as it is, none needs quotes or trimming, and the line
  /// is neither blank nor a comment unless it is empty.
  bool plain = false;
};

namespace detail {
// Bytes that make a line not plain: below '$' (0x24: '\t', '\r', ' ', '"',
// '#' and the other controls) or above 0x7f.
constexpr bool is_special(unsigned char c) { return c < 0x24 || c > 0x7f; }
}  // namespace detail

/// Scans the line that starts at text[pos] (pos < size): its end, whether
/// it is plain, and the offsets from `pos` of its first `cap` commas into
/// `comma`. Reads text[pos, size) only.
inline Line scan_line(const char* text, std::size_t size, std::size_t pos, std::size_t* comma, unsigned cap) {
  const char* base = text + pos;
  const std::size_t avail = size - pos;
  unsigned n = 0;
  constexpr std::size_t none = ~std::size_t(0);
  std::size_t special = none;  // the offset of the one special byte seen
  bool many = false;           // more than one special byte
  std::size_t end = 0;         // the '\n', or avail
#if defined(__SSE2__)
  const __m128i nl_v = _mm_set1_epi8('\n'), comma_v = _mm_set1_epi8(','), special_v = _mm_set1_epi8(0x24);
  for (std::size_t off = 0;; off += 16) {
    __m128i v;
    if (avail - off >= 16) {
      v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + off));
    } else {  // the text's last bytes: a '\n' after them ends the line there
      alignas(16) char tail[16];
      std::memset(tail, '\n', sizeof tail);
      std::memcpy(tail, base + off, avail - off);
      v = _mm_load_si128(reinterpret_cast<const __m128i*>(tail));
    }
    const auto nl = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, nl_v)));
    auto cm = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, comma_v)));
    // Signed compare: bytes above 0x7f are negative, below '$' too.
    auto sp = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmplt_epi8(v, special_v)));
    const unsigned before = nl ? (nl & (0u - nl)) - 1 : 0xffffu;  // the bits before the line end
    cm &= before;
    sp &= before;
    for (; cm; cm &= cm - 1, ++n)
      if (n < cap) comma[n] = off + static_cast<unsigned>(std::countr_zero(cm));
    if (sp) {
      if (special != none || (sp & (sp - 1))) many = true;
      special = off + static_cast<unsigned>(std::countr_zero(sp));
    }
    if (nl) {
      end = off + static_cast<unsigned>(std::countr_zero(nl));
      break;
    }
  }
#else
  for (; end < avail && base[end] != '\n'; ++end) {
    const auto c = static_cast<unsigned char>(base[end]);
    if (c == ',') {
      if (n < cap) comma[n] = end;
      ++n;
    } else if (detail::is_special(c)) {
      if (special != none) many = true;
      special = end;
    }
  }
#endif
  Line line;
  line.commas = n;
  line.next = end < avail ? pos + end + 1 : size;
  const bool cr = end > 0 && base[end - 1] == '\r';
  line.length = cr ? end - 1 : end;
  line.plain = special == none || (!many && cr && special == end - 1);
  return line;
}

/// The number of '\n' in p[0, n).
inline std::size_t count_line_ends(const char* p, std::size_t n) {
  std::size_t count = 0, i = 0;
#if defined(__SSE2__)
  const __m128i nl = _mm_set1_epi8('\n');
  while (n - i >= 16) {
    // Up to 255 rounds of 16 bytes: each byte of `acc` counts its lane's
    // line ends (a match is -1), then the lanes are summed.
    __m128i acc = _mm_setzero_si128();
    const std::size_t rounds = std::min<std::size_t>((n - i) / 16, 255);
    for (std::size_t r = 0; r < rounds; ++r, i += 16)
      acc = _mm_sub_epi8(acc, _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)), nl));
    const __m128i sums = _mm_sad_epu8(acc, _mm_setzero_si128());
    count += static_cast<std::size_t>(_mm_cvtsi128_si32(sums)) +
             static_cast<std::size_t>(_mm_cvtsi128_si32(_mm_unpackhi_epi64(sums, sums)));
  }
#endif
  for (; i < n; ++i) count += p[i] == '\n';
  return count;
}

}  // namespace plumb::scan
