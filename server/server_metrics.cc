#include "server/server_metrics.h"

#include <cstdint>

#include "server/metrics/process_metrics.h"
#include "server/metrics/prometheus_text.h"

#ifndef MOTIONQ_VERSION
#error "MOTIONQ_VERSION must name the project version"
#endif

namespace motionq::server {

std::string RenderServerMetrics(const metrics::RpcMetrics& rpcs, const engine::MotionEngine& engine,
                                const UploadAdmission& uploads) {
  using metrics::PrometheusText;
  using Type = PrometheusText::Type;
  PrometheusText page;
  rpcs.Render(page);
  const auto gauge = [&page](absl::string_view name, absl::string_view help, double value) {
    page.Family(name, Type::kGauge, help);
    page.Sample(name, {}, value);
  };
  const auto counter = [&page](absl::string_view name, absl::string_view help, std::int64_t value) {
    page.Family(name, Type::kCounter, help);
    page.Sample(name, {}, static_cast<std::uint64_t>(value));
  };
  gauge("motionq_clips_indexed", "Clips in the search index.",
        static_cast<double>(engine.index().size()));
  gauge("motionq_codebook_active_version", "Version of the active codebook.",
        static_cast<double>(engine.codebook()->version));
  gauge("motionq_database_size_bytes", "Size of the database file and its write-ahead log.",
        static_cast<double>(engine.database_bytes()));
  const engine::IngestCounts ingested = engine.ingest_counts();
  counter("motionq_uploads_total", "Clips stored, or found already stored, by UploadClip.",
          ingested.uploads);
  counter("motionq_upload_bytes_total", "AMC bytes of the clips counted by motionq_uploads_total.",
          ingested.bytes);
  counter("motionq_upload_frames_total",
          "AMC frames of the clips counted by motionq_uploads_total.", ingested.frames);
  gauge("motionq_clip_streams_in_flight",
        "Clip streams (UploadClip, SearchByExample) being received.", uploads.in_flight());
  gauge("motionq_clip_streams_limit", "Clip streams received at once at most.", uploads.limit());
  page.Family("motionq_build_info", Type::kGauge, "The motionq-server version; always 1.");
  page.Sample("motionq_build_info", {{"version", MOTIONQ_VERSION}}, 1.0);
  metrics::RenderProcessMetrics(page);
  return page.text();
}

}  // namespace motionq::server
