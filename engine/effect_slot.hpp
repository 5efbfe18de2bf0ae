// EffectSlot<T>: the storage of one optional effect in Model or State. Empty
// when the scene does not name the effect (one null pointer, no allocation);
// filled once when the model or state is built. Unlike std::optional it costs
// an absent effect nothing inline, and unlike unique_ptr it copies deeply, so
// a State can be duplicated (for determinism checks and snapshots).
#pragma once

#include <memory>
#include <utility>

namespace heritage::engine {

template <typename T>
class EffectSlot {
 public:
  EffectSlot() = default;
  explicit EffectSlot(T value) : p_(std::make_unique<T>(std::move(value))) {}
  EffectSlot(const EffectSlot& o) : p_(o.p_ ? std::make_unique<T>(*o.p_) : nullptr) {}
  EffectSlot& operator=(const EffectSlot& o) {
    if (this != &o) p_ = o.p_ ? std::make_unique<T>(*o.p_) : nullptr;
    return *this;
  }
  EffectSlot(EffectSlot&&) noexcept = default;
  EffectSlot& operator=(EffectSlot&&) noexcept = default;

  explicit operator bool() const { return p_ != nullptr; }
  T* get() { return p_.get(); }
  const T* get() const { return p_.get(); }
  T& operator*() { return *p_; }
  const T& operator*() const { return *p_; }
  T* operator->() { return p_.get(); }
  const T* operator->() const { return p_.get(); }

 private:
  std::unique_ptr<T> p_;
};

}  // namespace heritage::engine
