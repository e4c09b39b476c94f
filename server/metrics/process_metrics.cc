#include "server/metrics/process_metrics.h"

#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "util/file.h"

namespace motionq::server::metrics {
namespace {

// "btime SECONDS" of /proc/stat.
absl::StatusOr<double> BootTimeSeconds() {
  absl::StatusOr<std::string> stat = ReadFile("/proc/stat");
  if (!stat.ok()) return stat.status();
  for (absl::string_view line : absl::StrSplit(*stat, '\n')) {
    if (!absl::ConsumePrefix(&line, "btime ")) continue;
    double seconds = 0;
    if (absl::SimpleAtod(line, &seconds)) return seconds;
  }
  return absl::InternalError("/proc/stat has no btime line");
}

}  // namespace

absl::StatusOr<ProcessFigures> ParseProcStat(absl::string_view stat, long ticks_per_second,
                                             long page_bytes, double boot_time_seconds) {
  // The command name is in parentheses and may itself hold spaces and parentheses.
  const auto close = stat.rfind(')');
  if (close == absl::string_view::npos) {
    return absl::InvalidArgumentError("process stat: no \")\" after the command name");
  }
  const std::vector<absl::string_view> fields =
      absl::StrSplit(stat.substr(close + 1), ' ', absl::SkipEmpty());
  // fields[0] is field 3 (state) of proc(5): field N is fields[N - 3].
  constexpr std::size_t kUtime = 14 - 3, kStime = 15 - 3, kStart = 22 - 3, kVsize = 23 - 3,
                        kRss = 24 - 3;
  if (fields.size() <= kRss) {
    return absl::InvalidArgumentError(
        absl::StrCat("process stat: ", fields.size() + 2, " fields, expected at least 24"));
  }
  std::uint64_t utime = 0, stime = 0, start = 0, vsize = 0, rss = 0;
  if (!absl::SimpleAtoi(fields[kUtime], &utime) || !absl::SimpleAtoi(fields[kStime], &stime) ||
      !absl::SimpleAtoi(fields[kStart], &start) || !absl::SimpleAtoi(fields[kVsize], &vsize) ||
      !absl::SimpleAtoi(fields[kRss], &rss)) {
    return absl::InvalidArgumentError("process stat: a time or size field is not a number");
  }
  ProcessFigures figures;
  const double tick = 1.0 / static_cast<double>(ticks_per_second);
  figures.cpu_seconds = static_cast<double>(utime + stime) * tick;
  figures.start_time_seconds = boot_time_seconds + static_cast<double>(start) * tick;
  figures.virtual_bytes = vsize;
  figures.resident_bytes = rss * static_cast<std::uint64_t>(page_bytes);
  return figures;
}

absl::StatusOr<ProcessFigures> ReadProcessFigures() {
  absl::StatusOr<std::string> stat = ReadFile("/proc/self/stat");
  if (!stat.ok()) return stat.status();
  absl::StatusOr<double> boot = BootTimeSeconds();
  if (!boot.ok()) return boot.status();
  absl::StatusOr<ProcessFigures> figures =
      ParseProcStat(*stat, sysconf(_SC_CLK_TCK), sysconf(_SC_PAGESIZE), *boot);
  if (!figures.ok()) {
    return absl::InternalError(absl::StrCat("/proc/self/stat: ", figures.status().message()));
  }
  std::error_code error;
  for (std::filesystem::directory_iterator it("/proc/self/fd", error), end; !error && it != end;
       it.increment(error)) {
    ++figures->open_fds;
  }
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0) figures->max_fds = limit.rlim_cur;
  return figures;
}

void RenderProcessMetrics(PrometheusText& page) {
  const absl::StatusOr<ProcessFigures> figures = ReadProcessFigures();
  if (!figures.ok()) return;
  using Type = PrometheusText::Type;
  page.Family("process_cpu_seconds_total", Type::kCounter,
              "Total user and system CPU time spent in seconds.");
  page.Sample("process_cpu_seconds_total", {}, figures->cpu_seconds);
  page.Family("process_resident_memory_bytes", Type::kGauge, "Resident memory size in bytes.");
  page.Sample("process_resident_memory_bytes", {}, figures->resident_bytes);
  page.Family("process_virtual_memory_bytes", Type::kGauge, "Virtual memory size in bytes.");
  page.Sample("process_virtual_memory_bytes", {}, figures->virtual_bytes);
  page.Family("process_start_time_seconds", Type::kGauge,
              "Start time of the process since unix epoch in seconds.");
  page.Sample("process_start_time_seconds", {}, figures->start_time_seconds);
  page.Family("process_open_fds", Type::kGauge, "Number of open file descriptors.");
  page.Sample("process_open_fds", {}, figures->open_fds);
  page.Family("process_max_fds", Type::kGauge, "Maximum number of open file descriptors.");
  page.Sample("process_max_fds", {}, figures->max_fds);
}

}  // namespace motionq::server::metrics
