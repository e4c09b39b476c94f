// Small statistics and process readings shared by the benchmarks' own timing loops.
#ifndef MOTIONQ_BENCH_MEASUREMENTS_H_
#define MOTIONQ_BENCH_MEASUREMENTS_H_

#include <vector>

namespace motionq::bench {

// The value at `fraction` (0.5: the median; 0.99: p99) of `values`, nearest rank from below;
// 0 for no values.
double Percentile(std::vector<double> values, double fraction);
// CPU time of the calling thread in ms: steadier than wall time on a shared machine.
double ThreadCpuMilliseconds();
// A "VmRSS:"-style field of /proc/self/status (or /proc/PID/status) in kB; -1 when absent.
long ProcStatusKb(const char* field);
long ProcStatusKb(int pid, const char* field);

}  // namespace motionq::bench

#endif  // MOTIONQ_BENCH_MEASUREMENTS_H_
