#pragma once
// A process-wide cache of immutable objects loaded from files (textures, environment maps), so
// that scenes and the instances in them share one copy: least recently used entries beyond a
// byte budget are dropped (objects in use stay alive through their shared_ptr). Thread-safe;
// a load runs under the lock, so each file is read once.
#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace binsynth {

template <class T>
class SharedCache {
 public:
  explicit SharedCache(size_t budgetBytes) : budget_(budgetBytes) {}

  // T::bytes() gives an entry's size.
  std::shared_ptr<const T> get(const std::string& key, const std::function<std::shared_ptr<const T>()>& load) {
    std::lock_guard<std::mutex> lock(m_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      order_.splice(order_.begin(), order_, it->second.position);
      return it->second.value;
    }
    std::shared_ptr<const T> v = load();
    order_.push_front(key);
    const size_t bytes = v->bytes();
    entries_[key] = {v, bytes, order_.begin()};
    total_ += bytes;
    while (total_ > budget_ && order_.size() > 1) {
      auto last = entries_.find(order_.back());
      total_ -= last->second.bytes;
      entries_.erase(last);
      order_.pop_back();
    }
    return v;
  }

 private:
  struct Entry {
    std::shared_ptr<const T> value;
    size_t bytes = 0;
    std::list<std::string>::iterator position;
  };
  size_t budget_, total_ = 0;
  std::mutex m_;
  std::list<std::string> order_;
  std::map<std::string, Entry> entries_;
};

}  // namespace binsynth
