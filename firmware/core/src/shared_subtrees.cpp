#include "korevo/core/shared_subtrees.hpp"

#include <cstring>

namespace korevo {

bool SharedSubtrees::same_program(const Program& p) const {
  return seen_ && p.count == program_.count && p.mask_count == program_.mask_count &&
         std::memcmp(p.nodes, program_.nodes, sizeof(Node) * p.count) == 0 &&
         std::memcmp(p.masks, program_.masks, sizeof(Mask) * p.mask_count) == 0;
}

void SharedSubtrees::find_repeated_scalars(const Program& p) {
  // Per node: a CoGH, CoGV or MMEAN subtree holding no WRITE, whose order
  // among writes would matter. Programs are small.
  bool candidate[kMaxNodes];
  for (int i = 0; i < p.count; ++i) {
    const Op op = kSignatures[p.nodes[i].sig].op;
    bool write = false;
    for (int j = i + 1; j < i + p.nodes[i].size; ++j) write = write || kSignatures[p.nodes[j].sig].op == Op::WRITE;
    candidate[i] = (op == Op::CoGH || op == Op::CoGV || op == Op::MMEAN) && !write;
  }
  for (int i = 0; i < p.count; ++i) scalar_class_[i] = kNone;
  for (int i = 0; i < p.count; ++i) {
    if (!candidate[i] || scalar_class_[i] != kNone) continue;
    bool repeated = false;
    for (int j = i + p.nodes[i].size; j < p.count; ++j)  // later subtrees outside i's
      if (candidate[j] && scalar_class_[j] == kNone && p.nodes[j].size == p.nodes[i].size &&
          std::memcmp(&p.nodes[j], &p.nodes[i], sizeof(Node) * p.nodes[i].size) == 0) {
        scalar_class_[j] = static_cast<std::int16_t>(i);
        repeated = true;
      }
    if (repeated) scalar_class_[i] = static_cast<std::int16_t>(i);
  }
}

void SharedSubtrees::begin(const Program& p) {
  // Every kept scalar is of an earlier frame now (and of an earlier program
  // when p changes below).
  if (++frame_ == 0) {  // wrapped
    for (auto& k : scalar_kept_) k.frame = 0;
    frame_ = 1;
  }
  if (!same_program(p)) {
    program_.count = p.count;
    program_.mask_count = p.mask_count;
    std::memcpy(program_.nodes, p.nodes, sizeof(Node) * p.count);
    std::memcpy(program_.masks, p.masks, sizeof(Mask) * p.mask_count);
    seen_ = true;
    for (int m = 0; m < p.mask_count; ++m) {
      int first = m;
      for (int k = 0; k < m && first == m; ++k)
        if (p.masks[k].side == p.masks[m].side &&
            std::memcmp(p.masks[k].coef, p.masks[m].coef, sizeof p.masks[m].coef) == 0)
          first = k;
      canonical_mask_[m] = static_cast<std::int8_t>(first);
    }
    find_repeated_scalars(p);
  }
  for (int vn = 1; vn < keys_; ++vn) kept_of_[vn] = nullptr;
  keys_ = 1;
  kept_count_ = 0;
}

int SharedSubtrees::value_number(const Key& key) {
  // An input without a number is unknown: its result cannot be matched.
  if (key.in[0] == kNone || key.in[1] == kNone) return kNone;
  for (int vn = 1; vn < keys_; ++vn)
    if (key_[vn] == key) return vn;
  if (keys_ == kMaxNodes + 1) return kNone;  // unreachable: one key a node at most
  key_[keys_] = key;
  return keys_++;
}

Elem* SharedSubtrees::reserve(int vn) {
  if (vn <= kImage || kept_of_[vn] || kept_count_ == kMaxKept) return nullptr;
  return buffers_[kept_count_].data;
}

void SharedSubtrees::keep(int vn, int w, int h, bool wide) {
  Kept& k = buffers_[kept_count_++];
  k.w = static_cast<std::int16_t>(w);
  k.h = static_cast<std::int16_t>(h);
  k.wide = wide;
  kept_of_[vn] = &k;
}

}  // namespace korevo
