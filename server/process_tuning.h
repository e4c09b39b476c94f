// Process-wide settings for a serving process: glibc malloc and abseil's mutexes.
//
// malloc: one upload moves tens of megabytes through short-lived buffers (gRPC messages, the AMC
// text, the parsed frames, the compressed copy). With glibc's defaults, blocks that large are
// mmap'ed and unmapped again, or trimmed off the top of the heap, on every free, so each upload
// pays fresh page faults and TLB shootdowns for all of them, a large share of a large upload's
// server time (bench/server_benchmark.cc measures uploads). Serving blocks below 32 MiB from
// the heap, keeping up to 128 MiB of freed memory there and one arena per core lets the next
// upload reuse warm pages.
//
// Mutexes: Debian's abseil is built with deadlock detection on, so every absl::Mutex that gRPC
// locks also updates a process-wide lock graph under a global spin lock, which roughly doubles
// the CPU a loaded server spends in abseil's mutex code. Detection is turned off: the server's
// own locks are std:: ones and tested under sanitizers.
//
// Call TuneProcessForServing once at start-up, before other threads exist. The malloc parts have
// no effect with another C library.
#ifndef MOTIONQ_SERVER_PROCESS_TUNING_H_
#define MOTIONQ_SERVER_PROCESS_TUNING_H_

namespace motionq::server {

void TuneProcessForServing();

// Returns the heap's free pages to the system. Loading the index passes every clip's features
// through short-lived copies; freed, they would stay resident (up to the trim threshold above
// and in fragments below the top of the heap, about a quarter of the process at 100,000 clips).
// Call after the index is loaded; safe from any thread.
void ReleaseFreedMemory();

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_PROCESS_TUNING_H_
