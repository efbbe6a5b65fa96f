// Fork/join edges for ThreadSanitizer. Debian's libtbb.so is not built with -fsanitize=thread, so
// TSan cannot see the synchronisation by which tbb::parallel_for hands work to its threads and
// waits for them, and reports every access on either side as a race. Bracketing each parallel body
// with these calls declares the happens-before that parallel_for guarantees (the caller's writes
// before the bodies, the bodies' writes before the caller continues), so TSan still checks the
// bodies against each other. Without -fsanitize=thread they compile to nothing.
#pragma once

#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* address);
extern "C" void __tsan_release(void* address);
extern "C" void AnnotateIgnoreReadsBegin(const char* file, int line);
extern "C" void AnnotateIgnoreReadsEnd(const char* file, int line);
#endif

namespace knurl {

class ForkJoinEdges {
 public:
  // Before parallel_for, on the calling thread.
  void Fork() { Release(&fork_); }
  // First thing in every parallel body.
  void EnterBody() { Acquire(&fork_); }
  // Last thing in every parallel body.
  void LeaveBody() { Release(&join_); }
  // After parallel_for returned, on the calling thread.
  void Join() { Acquire(&join_); }

  // Around a body's reads of what TBB wrote after Fork() (its copy of the body, the subrange it
  // hands over), which must come before EnterBody(): TBB orders them, invisibly, so they alone
  // are not checked.
  static void BeginTbbReads();
  static void EndTbbReads();

 private:
#if defined(__SANITIZE_THREAD__)
  static void Release(char* token) { __tsan_release(token); }
  static void Acquire(char* token) { __tsan_acquire(token); }
#else
  static void Release(char*) {}
  static void Acquire(char*) {}
#endif
  char fork_ = 0, join_ = 0;
};

#if defined(__SANITIZE_THREAD__)
inline void ForkJoinEdges::BeginTbbReads() { AnnotateIgnoreReadsBegin(__FILE__, __LINE__); }
inline void ForkJoinEdges::EndTbbReads() { AnnotateIgnoreReadsEnd(__FILE__, __LINE__); }
#else
inline void ForkJoinEdges::BeginTbbReads() {}
inline void ForkJoinEdges::EndTbbReads() {}
#endif

}  // namespace knurl
