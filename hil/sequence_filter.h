// Which answers of a sequenced HIL link (framed, ASCII) quadsim accepts, by their seq
// (docs/hil-protocol.md, "framed"). Sequence numbers are compared in serial-number
// arithmetic (RFC 1982) modulo 2^32, so the order survives the wrap after 0xFFFFFFFF.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace quadsim {

/// a - b modulo 2^32 as a signed distance: > 0 when a is newer than b.
inline int32_t seqDistance(uint32_t a, uint32_t b) { return static_cast<int32_t>(a - b); }

enum class SeqVerdict { kAccept, kDuplicate, kLate, kReordered };

class SequenceFilter {
 public:
  /// The verdict on an answer carrying `seq`, `current` being the seq of the newest state
  /// sent. Lockstep: only the answer to `current` is accepted, and only while `waiting`.
  SeqVerdict check(uint32_t seq, uint32_t current, bool lockstep, bool waiting) const {
    if (any_) {
      const int32_t behind = seqDistance(last_, seq);
      const size_t slot = seq % kWindow;
      if (behind >= 0 && behind < static_cast<int32_t>(kWindow) && valid_[slot] && recent_[slot] == seq)
        return SeqVerdict::kDuplicate;
    }
    if (seqDistance(seq, current) > 0) return SeqVerdict::kReordered;  // a state never sent
    if (lockstep && (!waiting || seq != current)) return SeqVerdict::kLate;
    if (any_ && seqDistance(seq, last_) < 0) return SeqVerdict::kReordered;  // free-running
    return SeqVerdict::kAccept;
  }
  /// Records an accepted answer.
  void accept(uint32_t seq) {
    last_ = seq;
    recent_[seq % kWindow] = seq;
    valid_[seq % kWindow] = true;
    any_ = true;
  }

 private:
  static constexpr size_t kWindow = 64;  // duplicates recognised this far back (2^32 % 64 == 0)
  bool any_ = false;
  uint32_t last_ = 0;
  std::array<uint32_t, kWindow> recent_{};  // seqs accepted lately, at seq % kWindow
  std::array<bool, kWindow> valid_{};       // whether recent_[i] holds an accepted seq
};

}  // namespace quadsim
