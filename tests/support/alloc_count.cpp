// See alloc_count.hpp.  The malloc interposition follows tests/test_laws.cpp: the real
// functions are looked up with dlsym(RTLD_NEXT), and what dlsym itself allocates while
// they are being looked up comes from a small static arena that is never freed.
//
// Under AddressSanitizer (and the other sanitizers that bring their own allocator:
// thread, memory) the sanitizer already owns malloc and operator new: interposing them
// again crashed test_laws at start-up.  There nothing is replaced; the count comes from
// the sanitizer allocator's own hook, called on every allocation (malloc & co. and
// operator new alike), so the counts mean the same.
#include <walker/tests/support/alloc_count.hpp>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define WALKER_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define WALKER_SANITIZER_ALLOCATOR 1
#endif
#endif

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__GLIBC__)
#include <dlfcn.h>
#endif

namespace walker::testing::alloc_count {
namespace {
std::atomic<long> g_count{0};
std::atomic<int> g_on{0};
}  // namespace
inline void note() {
  if (g_on.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
}
long count() { return g_count.load(); }
Scope::Scope() : start_(g_count.load()) { g_on.fetch_add(1); }
Scope::~Scope() { g_on.fetch_sub(1); }
long Scope::allocations() const { return g_count.load() - start_; }
}  // namespace walker::testing::alloc_count

#if defined(WALKER_SANITIZER_ALLOCATOR)
// The sanitizer runtime's allocator hook (sanitizer/allocator_interface.h, which GCC does
// not ship; the runtime has it either way).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));

namespace {
void onMalloc(const volatile void*, std::size_t) { walker::testing::alloc_count::note(); }
void onFree(const volatile void*) {}
const int g_hooks = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
}  // namespace

namespace walker::testing::alloc_count {
bool mallocInterposed() { return g_hooks > 0; }
}  // namespace walker::testing::alloc_count

#elif defined(__GLIBC__)
namespace {
namespace ac = walker::testing::alloc_count;
alignas(std::max_align_t) char boot[1 << 14];
std::size_t boot_used = 0;
bool isBoot(const void* p) {
  return static_cast<const char*>(p) >= boot && static_cast<const char*>(p) < boot + sizeof boot;
}
void* bootAlloc(std::size_t n) {
  n = (n + 15) & ~std::size_t(15);
  if (boot_used + n > sizeof boot) return nullptr;
  void* p = boot + boot_used;
  boot_used += n;
  return p;
}
using Malloc = void* (*)(std::size_t);
using Calloc = void* (*)(std::size_t, std::size_t);
using Realloc = void* (*)(void*, std::size_t);
using Free = void (*)(void*);
using Memalign = void* (*)(std::size_t, std::size_t);
using PosixMemalign = int (*)(void**, std::size_t, std::size_t);
Malloc real_malloc = nullptr;
Calloc real_calloc = nullptr;
Realloc real_realloc = nullptr;
Free real_free = nullptr;
Memalign real_memalign = nullptr, real_aligned_alloc = nullptr;
PosixMemalign real_posix_memalign = nullptr;
bool resolving = false;
void resolve() {
  if (resolving || real_free) return;
  resolving = true;
  real_malloc = reinterpret_cast<Malloc>(dlsym(RTLD_NEXT, "malloc"));
  real_calloc = reinterpret_cast<Calloc>(dlsym(RTLD_NEXT, "calloc"));
  real_realloc = reinterpret_cast<Realloc>(dlsym(RTLD_NEXT, "realloc"));
  real_memalign = reinterpret_cast<Memalign>(dlsym(RTLD_NEXT, "memalign"));
  real_aligned_alloc = reinterpret_cast<Memalign>(dlsym(RTLD_NEXT, "aligned_alloc"));
  real_posix_memalign = reinterpret_cast<PosixMemalign>(dlsym(RTLD_NEXT, "posix_memalign"));
  real_free = reinterpret_cast<Free>(dlsym(RTLD_NEXT, "free"));
  resolving = false;
}
}  // namespace

namespace walker::testing::alloc_count {
bool mallocInterposed() { return true; }
}  // namespace walker::testing::alloc_count

extern "C" {
void* malloc(std::size_t n) noexcept {
  if (!real_malloc) resolve();
  if (!real_malloc) return bootAlloc(n);
  ac::note();
  return real_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  if (!real_calloc) resolve();
  if (!real_calloc) return bootAlloc(k * n);
  ac::note();
  return real_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (p && isBoot(p)) {
    void* q = malloc(n);
    if (q) std::memcpy(q, p, std::min<std::size_t>(n, boot + sizeof boot - static_cast<char*>(p)));
    return q;
  }
  if (!real_realloc) resolve();
  if (!real_realloc) return bootAlloc(n);
  ac::note();
  return real_realloc(p, n);
}
void free(void* p) noexcept {
  if (!p || isBoot(p)) return;
  if (!real_free) resolve();
  if (real_free) real_free(p);
}
void* memalign(std::size_t a, std::size_t n) noexcept {
  if (!real_memalign) resolve();
  ac::note();
  return real_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  if (!real_aligned_alloc) resolve();
  ac::note();
  return real_aligned_alloc(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) noexcept {
  if (!real_posix_memalign) resolve();
  ac::note();
  return real_posix_memalign(p, a, n);
}
}  // extern "C"
#else
namespace walker::testing::alloc_count {
bool mallocInterposed() { return false; }
}  // namespace walker::testing::alloc_count
#endif  // __GLIBC__

#if !defined(WALKER_SANITIZER_ALLOCATOR)
namespace {
void* countedNew(std::size_t n) {
#if !defined(__GLIBC__)
  walker::testing::alloc_count::note();  // malloc is not interposed: count here
#endif
  if (void* p = std::malloc(n ? n : 1)) return p;  // counted by the interposed malloc
  throw std::bad_alloc();
}
void* countedAlignedNew(std::size_t n, std::align_val_t al) {
#if !defined(__GLIBC__)
  walker::testing::alloc_count::note();
#endif
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  void* p = nullptr;
  if (posix_memalign(&p, a, n ? n : 1) != 0) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return countedNew(n); }
void* operator new[](std::size_t n) { return countedNew(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return countedNew(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return countedNew(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return countedAlignedNew(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return countedAlignedNew(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return countedAlignedNew(n, a); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return countedAlignedNew(n, a); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#endif  // !WALKER_SANITIZER_ALLOCATOR
