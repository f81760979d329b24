#pragma once
// Between the evaluation's two files: evaluation-job.cpp assembles the rows (every clip analysed and
// generated as `animate` does), evaluation-report.cpp writes the reports (metrics.md, index.html,
// seeds.json/.md; metrics_markdown, row_file_name and run_evaluation_seeds are in evaluation-job.h).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "think2sing/audio/analysis.h"

#include "think2sing/audio/frame-features.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/pipeline/evaluation-job.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

// Each clip's song analysis by clip name (EvaluationRequest::analyses).
struct SongAnalyses {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const Analysis>> by_clip;
};

// index.html: a bar chart per metric over the rows, then for the first clip GT vs generated curves per
// region with the GT subtitles as bands, and jaw opening vs loudness with the music beats.
std::string report_html(const std::vector<EvaluationRow>& rows, const std::string& clip, const MotionSequence& gt,
                        const MotionSequence& generated, const FrameFeatures& features,
                        const std::vector<MotionSubtitle>& subtitles, const std::vector<double>& beats,
                        const std::string& table_md);

}  // namespace t2s
