// Message::operator new and delete: a small per-thread cache of freed blocks.
//
// Decoding a message makes one heap object per nested message: a TrexPlan of
// 10 tokens of 5 attributes makes 60, of two sizes, and 11 message-lists
// (std::vector<Inline<T>>, whose std::allocator is specialised in
// imc/message.hpp to take its blocks here too), and an application that
// decodes one packet after another frees as many before the next decode.
// General-purpose allocators keep only a few freed blocks of one size at hand
// (glibc's per-thread cache holds 7 of each), so most of those 60 went to
// malloc's slower paths. Here each thread keeps the blocks it frees in a list
// per size class, up to a bound per class; past it, and when the thread ends,
// blocks go back to ::operator delete. A block may be freed by another thread
// than the one that made it: every block comes from ::operator new.
//
// Built with AddressSanitizer the cache is left out, so that the sanitizer
// sees every message freed; and with IMC_MESSAGE_CACHE defined to 0 (the
// CMake option IMC_MESSAGE_CACHE=OFF).
#include <cstddef>
#include <cstdint>
#include <new>

#include "imc/message.hpp"

#ifndef IMC_MESSAGE_CACHE
#if defined(__SANITIZE_ADDRESS__)
#define IMC_MESSAGE_CACHE 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IMC_MESSAGE_CACHE 0
#endif
#endif
#endif
#ifndef IMC_MESSAGE_CACHE
#define IMC_MESSAGE_CACHE 1
#endif

namespace imc {

#if IMC_MESSAGE_CACHE

namespace {

/// Block sizes are rounded up to a multiple of this.
constexpr std::size_t granule = 16;
/// Size classes cached: blocks of 16 to 1024 bytes. Larger ones are not.
constexpr std::size_t class_count = 64;
/// The most bytes of free blocks a thread keeps in one class.
constexpr std::size_t bytes_per_class = 64 * 1024;

struct FreeBlock {
  FreeBlock* next;
};

/// One thread's cache. Zero-initialised and trivially destructible, so that
/// reaching it costs no initialisation check. room[c] is how many more blocks
/// class c takes: 0 in every class until the thread keeps its first block
/// (free_slow then opens the cache and makes the Releaser that empties it
/// when the thread ends), and 0 again from then on. So the common delete
/// tests one count, and saves no register for a call.
struct Cache {
  FreeBlock* head[class_count];
  std::uint32_t room[class_count];
  /// What the thread's cache does with a freed block.
  enum class State : unsigned char {
    unused,  // no block kept yet (every room 0): the first one opens the cache
    open,    // blocks are kept, up to each class's room
    closed,  // the thread is ending: blocks are no longer kept (every room 0)
  } state;
};

thread_local Cache cache;

/// The most blocks of class c a thread keeps.
constexpr std::uint32_t most_kept(std::size_t c) noexcept {
  return static_cast<std::uint32_t>(bytes_per_class / ((c + 1) * granule));
}

struct Releaser {
  Releaser() = default;
  Releaser(const Releaser&) = delete;
  Releaser& operator=(const Releaser&) = delete;
  ~Releaser() {
    cache.state = Cache::State::closed;
    for (std::size_t c = 0; c < class_count; ++c) {
      cache.room[c] = 0;
      while (FreeBlock* b = cache.head[c]) {
        cache.head[c] = b->next;
        ::operator delete(b);
      }
    }
  }
};

void open_cache() {
  thread_local Releaser releaser;
  for (std::size_t c = 0; c < class_count; ++c)
    cache.room[c] = most_kept(c);
  cache.state = Cache::State::open;
}

/// The class of a block of `size` bytes (class c holds blocks of (c + 1) * granule).
constexpr std::size_t class_of(std::size_t size) noexcept {
  return (size - 1) / granule;
}

void keep(FreeBlock* b, std::size_t c) noexcept {
  b->next = cache.head[c];
  cache.head[c] = b;
  --cache.room[c];
}

/// Operator delete's other cases, out of line so that the common one (a
/// block kept) is a few loads and stores and one count tested: a null block,
/// a large one, a full class, the thread's first block (which opens its
/// cache) and a thread that is ending.
[[gnu::noinline]] void free_slow(void* block, std::size_t size) noexcept {
  if (block == nullptr) return;
  const std::size_t c = class_of(size);
  if (c < class_count && cache.state == Cache::State::unused) {
    open_cache();
    keep(static_cast<FreeBlock*>(block), c);
    return;
  }
  ::operator delete(block);
}

/// A block of at least `size` bytes: a freed one of its class when the cache
/// holds one.
inline void* take_block(std::size_t size) {
  const std::size_t c = class_of(size);
  if (c < class_count) {
    if (FreeBlock* b = cache.head[c]) {
      cache.head[c] = b->next;
      ++cache.room[c];
      return b;
    }
    return ::operator new((c + 1) * granule);
  }
  return ::operator new(size);
}

/// Frees a block that take_block(size) gave: into the cache, when its class has room.
inline void give_block(void* block, std::size_t size) noexcept {
  const std::size_t c = class_of(size);
  if (block != nullptr && c < class_count && cache.room[c] != 0) {
    keep(static_cast<FreeBlock*>(block), c);
    return;
  }
  free_slow(block, size);
}

}  // namespace

void* Message::operator new(std::size_t size) {
  return take_block(size);
}

void Message::operator delete(void* block, std::size_t size) noexcept {
  give_block(block, size);
}

namespace detail {
void* cached_block(std::size_t size) {
  return take_block(size);
}
void free_cached_block(void* block, std::size_t size) noexcept {
  give_block(block, size);
}

std::size_t cached_message_bytes() noexcept {
  if (cache.state != Cache::State::open) return 0;
  std::size_t bytes = 0;
  for (std::size_t c = 0; c < class_count; ++c)
    bytes += (most_kept(c) - cache.room[c]) * (c + 1) * granule;
  return bytes;
}
}  // namespace detail

#else  // IMC_MESSAGE_CACHE

namespace detail {
std::size_t cached_message_bytes() noexcept {
  return 0;
}
}  // namespace detail

void* Message::operator new(std::size_t size) {
  return ::operator new(size);
}
void Message::operator delete(void* block, std::size_t) noexcept {
  ::operator delete(block);
}

namespace detail {
void* cached_block(std::size_t size) {
  return ::operator new(size);
}
void free_cached_block(void* block, std::size_t) noexcept {
  ::operator delete(block);
}
}  // namespace detail

#endif  // IMC_MESSAGE_CACHE

}  // namespace imc
