#pragma once
// Private to fusion/voxel_map.cpp: the k <= 16 nearest candidates of a kNN search kept sorted in
// SSE2 lanes, each candidate inserted without a branch. The search's candidate loop was the front
// end's largest source of branch mispredictions: about half of a query's 28 candidates are taken,
// unpredictably, and each taken one shifted the list by a data-dependent count.
//
// Four (distance, index) lanes a register, ascending, unfilled ones at `empty` (the acceptance
// bound the search starts with). A candidate enters before the first lane farther than it: lanes
// are shifted up from there, the last one falls off. So the first k lanes are always the k nearest
// offered so far, ties in the order offered, and a candidate at or beyond lane k - 1 changes none
// of them: the same list and the same k-th distance as the scalar sorted insertion.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace afrlio::fusion::voxel_map_detail {

#if defined(__SSE2__)

template <int kRegisters>
class SortedLanes {
 public:
  static constexpr int kLanes = 4 * kRegisters;

  explicit SortedLanes(float empty) {
    for (int r = 0; r < kRegisters; ++r) {
      d_[r] = _mm_set1_ps(empty);
      i_[r] = _mm_set1_epi32(-1);
    }
  }

  void offer(float d2, std::int32_t index) {
    const __m128i d = _mm_castps_si128(_mm_set1_ps(d2));
    const __m128i id = _mm_set1_epi32(index);
    __m128i far_below = _mm_setzero_si128(), d_below = _mm_setzero_si128(), i_below = _mm_setzero_si128();
    for (int r = 0; r < kRegisters; ++r) {
      // Lanes farther than the candidate (a NaN is farther than none: it enters nowhere).
      const __m128i far = _mm_castps_si128(_mm_cmpgt_ps(d_[r], _mm_castsi128_ps(d)));
      const __m128i dr = _mm_castps_si128(d_[r]);
      // The same masks, distances and indices one lane up (lane i holds lane i - 1, lane 0 the
      // last lane of the register below; nothing below the first).
      const __m128i far_up = _mm_or_si128(_mm_slli_si128(far, 4), far_below);
      const __m128i d_up = _mm_or_si128(_mm_slli_si128(dr, 4), d_below);
      const __m128i i_up = _mm_or_si128(_mm_slli_si128(i_[r], 4), i_below);
      far_below = _mm_srli_si128(far, 12);
      d_below = _mm_srli_si128(dr, 12);
      i_below = _mm_srli_si128(i_[r], 12);
      // A lane not farther keeps its entry; the first farther one takes the candidate (the lane
      // below it is not farther); the others take the entry below them.
      d_[r] = _mm_castsi128_ps(select(far, select(far_up, d_up, d), dr));
      i_[r] = select(far, select(far_up, i_up, id), i_[r]);
    }
  }

  // Lane j (< kLanes) of the distances.
  float distance(int j) const {
    alignas(16) float d[kLanes];
    for (int r = 0; r < kRegisters; ++r) _mm_store_ps(d + 4 * r, d_[r]);
    return d[j];
  }
  void store(float* distances, std::int32_t* indices) const {
    for (int r = 0; r < kRegisters; ++r) {
      _mm_storeu_ps(distances + 4 * r, d_[r]);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(indices + 4 * r), i_[r]);
    }
  }

 private:
  static __m128i select(__m128i mask, __m128i a, __m128i b) {
    return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
  }

  __m128 d_[kRegisters];
  __m128i i_[kRegisters];
};

#endif  // __SSE2__

// The same list by the scalar sorted insertion (builds without SSE2): up to 16, k of them kept.
class SortedList {
 public:
  SortedList(float empty, int k) : k_(std::clamp(k, 1, 16)), accept_below_(empty), empty_(empty) {
    d_[0] = -std::numeric_limits<float>::infinity();  // a sentinel: the shift loop needs no index test
  }

  void offer(float d2, std::int32_t index) {
    if (!(d2 < accept_below_)) return;
    int i = std::min(count_, k_ - 1) + 1;  // d_[1 + j] holds entry j
    if (count_ < k_) ++count_;
    for (; d_[i - 1] > d2; --i) {  // after the entries not farther
      d_[i] = d_[i - 1];
      i_[i] = i_[i - 1];
    }
    d_[i] = d2;
    i_[i] = index;
    if (count_ == k_) accept_below_ = d_[k_];
  }

  float distance(int j) const { return j < count_ ? d_[1 + j] : empty_; }
  void store(float* distances, std::int32_t* indices) const {
    for (int j = 0; j < 16; ++j) {
      distances[j] = distance(j);
      indices[j] = j < count_ ? i_[1 + j] : -1;
    }
  }

 private:
  int k_;
  int count_ = 0;
  float accept_below_, empty_;
  std::array<float, 17> d_{};
  std::array<std::int32_t, 17> i_{};
};

}  // namespace afrlio::fusion::voxel_map_detail
