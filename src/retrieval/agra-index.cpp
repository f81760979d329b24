#include "think2sing/retrieval/agra-index.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

// Subtitle pieces shorter than this inside a line are not kept as exemplar events.
constexpr double kMinPieceS = 0.1;

const char* kAgraSchema = R"sql(
CREATE TABLE agra_meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE agra_lines(id INTEGER PRIMARY KEY, clip TEXT, song_id TEXT, singer_id TEXT, idx INTEGER,
                        start REAL, end REAL, text TEXT, emotion TEXT,
                        volume_level TEXT, pitch_level TEXT, rate_level TEXT);
CREATE TABLE agra_events(line_id INTEGER REFERENCES agra_lines(id), region TEXT, rel_start REAL, rel_end REAL,
                         description TEXT);
CREATE INDEX agra_events_line ON agra_events(line_id);
CREATE VIRTUAL TABLE agra_fts USING fts5(text, content='agra_lines', content_rowid='id');
)sql";

std::optional<Level> parse_level(const std::string& s) {
  if (s == "low") return Level::kLow;
  if (s == "moderate") return Level::kModerate;
  if (s == "high") return Level::kHigh;
  return std::nullopt;
}

void bind_level(Statement& st, int col, const std::string& level) {
  if (level.empty())
    st.bind_null(col);
  else
    st.bind(col, std::string_view(level));
}

}  // namespace

std::string_view retrieval_mode_name(RetrievalMode mode) {
  switch (mode) {
    case RetrievalMode::kAgra: return "agra";
    case RetrievalMode::kLyrics: return "lyrics";
    case RetrievalMode::kNone: return "none";
  }
  return "none";
}

std::optional<RetrievalMode> parse_retrieval_mode(std::string_view name) {
  for (RetrievalMode m : {RetrievalMode::kAgra, RetrievalMode::kLyrics, RetrievalMode::kNone})
    if (retrieval_mode_name(m) == name) return m;
  return std::nullopt;
}

std::string fts_query(std::string_view text) {
  std::vector<std::string> words;
  std::string w;
  auto flush = [&] {
    if (!w.empty() && std::find(words.begin(), words.end(), w) == words.end()) words.push_back(w);
    w.clear();
  };
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || u >= 0x80)
      w += static_cast<char>(std::tolower(u));
    else if (c != '\'')
      flush();
  }
  flush();
  std::string q;
  for (const auto& word : words) q += (q.empty() ? "\"" : " OR \"") + word + "\"";
  return q;
}

std::vector<MotionSubtitle> warp_events(const std::vector<RelativeEvent>& events, double source_duration,
                                        double target_start, double target_end) {
  std::vector<MotionSubtitle> out;
  if (source_duration <= 0.0 || target_end <= target_start) return out;
  const double scale = (target_end - target_start) / source_duration;
  for (const auto& e : events) {
    MotionSubtitle s;
    s.region = e.region;
    s.start = target_start + std::clamp(e.start, 0.0, source_duration) * scale;
    s.end = target_start + std::clamp(e.end, 0.0, source_duration) * scale;
    s.description = e.description;
    if (s.end > s.start) out.push_back(std::move(s));
  }
  return out;
}

std::size_t build_agra_index(const fs::path& data_dir, const fs::path& output) {
  const fs::path source = data_dir / "index.sqlite";
  if (!fs::exists(source)) throw InputError(source.string(), "no dataset index (run `think2sing dataset build` first)");
  const fs::path thresholds_path = data_dir / "thresholds.json";
  const DescriptorThresholds global = load_thresholds(thresholds_path);
  const fs::path target = output.empty() ? data_dir / "agra.sqlite" : output;
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path());

  Database src(source, false);
  struct Clip {
    std::int64_t id;
    std::string name, song, singer;
  };
  std::vector<Clip> clips;
  {
    auto st = src.prepare("SELECT id, name, song_id, singer_id FROM clips WHERE split = 'train' ORDER BY name");
    while (st.step()) clips.push_back({st.column_int(0), st.column_text(1), st.column_text(2), st.column_text(3)});
  }

  AtomicFile file(target);
  file.stream().close();
  std::size_t count = 0;
  {
    Database db(file.temp_path(), true);
    db.exec(kAgraSchema);
    db.transaction([&] {
      auto meta = db.prepare("INSERT INTO agra_meta(key, value) VALUES (?, ?)");
      meta.bind(1, std::string_view("format_version")).bind(2, std::string_view(std::to_string(kAgraIndexVersion))).run();
      meta.bind(1, std::string_view("thresholds")).bind(2, std::string_view(thresholds_to_json(global).dump())).run();
      meta.bind(1, std::string_view("source")).bind(2, std::string_view(fs::absolute(data_dir).string())).run();
      auto ins_line = db.prepare(
          "INSERT INTO agra_lines(clip, song_id, singer_id, idx, start, end, text, emotion, volume_level, pitch_level, "
          "rate_level) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
      auto ins_event = db.prepare("INSERT INTO agra_events(line_id, region, rel_start, rel_end, description) VALUES (?,?,?,?,?)");
      auto sel_lines = src.prepare(
          "SELECT idx, start, end, text, emotion, volume_level, pitch_level, rate_level FROM lines WHERE clip_id = ? "
          "ORDER BY idx");
      auto sel_subs = src.prepare("SELECT region, start, end, description FROM subtitles WHERE clip_id = ? ORDER BY start");
      for (const auto& clip : clips) {
        std::vector<MotionSubtitle> subs;
        sel_subs.bind(1, clip.id);
        while (sel_subs.step()) {
          auto region = parse_region(sel_subs.column_text(0));
          if (!region) continue;
          subs.push_back({sel_subs.column_double(1), sel_subs.column_double(2), *region, sel_subs.column_text(3), 0});
        }
        sel_subs.reset();
        sel_lines.bind(1, clip.id);
        while (sel_lines.step()) {
          const double start = sel_lines.column_double(1), end = sel_lines.column_double(2);
          const std::string text = sel_lines.column_text(3);
          if (end <= start || text.empty()) continue;
          ins_line.bind(1, std::string_view(clip.name))
              .bind(2, std::string_view(clip.song))
              .bind(3, std::string_view(clip.singer))
              .bind(4, sel_lines.column_int(0))
              .bind(5, start)
              .bind(6, end)
              .bind(7, std::string_view(text))
              .bind(8, std::string_view(sel_lines.column_text(4)));
          bind_level(ins_line, 9, sel_lines.column_text(5));
          bind_level(ins_line, 10, sel_lines.column_text(6));
          bind_level(ins_line, 11, sel_lines.column_text(7));
          ins_line.run();
          const std::int64_t line_id = db.last_insert_id();
          ++count;
          // Each subtitle's part inside the line, relative to the line start.
          for (const auto& s : subs) {
            const double a = std::max(s.start, start), b = std::min(s.end, end);
            if (b - a < kMinPieceS) continue;
            ins_event.bind(1, line_id)
                .bind(2, region_name(s.region))
                .bind(3, a - start)
                .bind(4, b - start)
                .bind(5, std::string_view(s.description))
                .run();
          }
        }
        sel_lines.reset();
      }
      db.exec("INSERT INTO agra_fts(agra_fts) VALUES ('rebuild')");
    });
  }
  file.commit();
  return count;
}

AgraIndex::AgraIndex(const fs::path& path) : path_(fs::is_directory(path) ? path / "agra.sqlite" : path) {
  if (!fs::exists(path_)) throw InputError(path_.string(), "no such AGRA index (build one with `think2sing index build DATA`)");
  db_ = std::make_unique<Database>(path_, false);
  try {
    auto meta = db_->prepare("SELECT key, value FROM agra_meta");
    std::map<std::string, std::string> m;
    while (meta.step()) m[meta.column_text(0)] = meta.column_text(1);
    if (m["format_version"] != std::to_string(kAgraIndexVersion))
      throw InputError(path_.string(), fmt::format("AGRA index format '{}', expected {}", m["format_version"], kAgraIndexVersion));
    thresholds_ = thresholds_from_json(nlohmann::json::parse(m["thresholds"]), path_.string());
    thresholds_.source = "global";
    if (auto w = m.find("weights"); w != m.end() && !w->second.empty()) {
      weights_ = AgraWeights::from_json(nlohmann::json::parse(w->second));
      tuned_ = true;
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path_.string(), std::string("not an AGRA index: ") + e.what());
  }
  auto st = db_->prepare(
      "SELECT id, clip, start, end, text, emotion, volume_level, pitch_level, rate_level, song_id FROM agra_lines ORDER BY id");
  std::unordered_map<std::int64_t, std::size_t> pos;
  while (st.step()) {
    Line l;
    l.id = st.column_int(0);
    l.clip = st.column_text(1);
    l.duration = st.column_double(3) - st.column_double(2);
    l.text = st.column_text(4);
    l.emotion = parse_emotion(st.column_text(5));
    l.volume = parse_level(st.column_text(6));
    l.pitch = parse_level(st.column_text(7));
    l.rate = parse_level(st.column_text(8));
    l.song = st.column_text(9);
    pos[l.id] = lines_.size();
    lines_.push_back(std::move(l));
  }
  auto ev = db_->prepare("SELECT line_id, region, rel_start, rel_end, description FROM agra_events ORDER BY line_id, rel_start");
  while (ev.step()) {
    auto it = pos.find(ev.column_int(0));
    auto region = parse_region(ev.column_text(1));
    if (it == pos.end() || !region) continue;
    lines_[it->second].events.push_back({*region, ev.column_double(2), ev.column_double(3), ev.column_text(4)});
  }
}

AgraIndex::~AgraIndex() = default;

AgraWeights AgraWeights::uniform(double level, double emotion) {
  AgraWeights w;
  for (auto& r : w.regions) r = {level / 3, level / 3, level / 3, emotion, 0.0};
  return w;
}

nlohmann::json AgraWeights::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const auto& w = regions[r];
    j[std::string(region_name(kAllRegions[r]))] = {
        {"volume", w.volume}, {"pitch", w.pitch}, {"rate", w.rate}, {"emotion", w.emotion}, {"duration", w.duration}};
  }
  return j;
}

AgraWeights AgraWeights::from_json(const nlohmann::json& j) {
  AgraWeights w;
  for (std::size_t r = 0; r < w.regions.size(); ++r) {
    const auto& o = j.at(std::string(region_name(kAllRegions[r])));
    auto& x = w.regions[r];
    x.volume = o.at("volume").get<double>();
    x.pitch = o.at("pitch").get<double>();
    x.rate = o.at("rate").get<double>();
    x.emotion = o.at("emotion").get<double>();
    x.duration = o.at("duration").get<double>();
  }
  return w;
}

void store_agra_weights(const fs::path& path, const AgraWeights& weights, const nlohmann::json& report) {
  { AgraIndex check(path); }  // an AGRA index of this version, or InputError
  const fs::path file = fs::is_directory(path) ? path / "agra.sqlite" : path;
  Database db(file, false);
  db.transaction([&] {
    auto st = db.prepare("INSERT OR REPLACE INTO agra_meta(key, value) VALUES (?, ?)");
    st.bind(1, std::string_view("weights"))
        .bind(2, std::string_view(weights.to_json().dump()))
        .run();
    st.bind(1, std::string_view("weights_report")).bind(2, std::string_view(report.dump())).run();
  });
}

std::vector<Exemplar> AgraIndex::query(const AgraQuery& q, RetrievalMode mode, int k, const AgraWeights& weights) const {
  std::vector<Exemplar> out;
  if (mode == RetrievalMode::kNone || k <= 0 || lines_.empty()) return out;
  // Lyric relevance: SQLite's bm25() is negative, smaller = better; negate and normalise by the best.
  std::unordered_map<std::int64_t, double> bm25;
  const std::string match = fts_query(q.text);
  if (!match.empty()) {
    auto st = db_->prepare("SELECT rowid, -bm25(agra_fts) FROM agra_fts WHERE agra_fts MATCH ?");
    st.bind(1, std::string_view(match));
    double best = 0.0;
    while (st.step()) {
      const double s = st.column_double(1);
      bm25[st.column_int(0)] = s;
      best = std::max(best, s);
    }
    for (auto& [id, s] : bm25) s = best > 0.0 ? s / best : 0.0;
  }
  const double query_duration = q.end - q.start;
  for (const auto& l : lines_) {
    if (!q.exclude_song.empty() && l.song == q.exclude_song) continue;
    auto it = bm25.find(l.id);
    if (mode == RetrievalMode::kLyrics && it == bm25.end()) continue;
    Exemplar e;
    e.line_id = l.id;
    e.clip = l.clip;
    e.text = l.text;
    e.emotion = l.emotion;
    e.volume = l.volume;
    e.pitch = l.pitch;
    e.rate = l.rate;
    e.duration = l.duration;
    e.bm25 = it == bm25.end() ? 0.0 : it->second;
    e.region_score.fill(e.bm25);
    if (mode == RetrievalMode::kAgra) {
      const bool volume = q.volume && q.volume == l.volume, pitch = q.pitch && q.pitch == l.pitch, rate = q.rate && q.rate == l.rate;
      e.level_agreement = volume + pitch + rate;
      e.emotion_match = q.emotion && q.emotion == l.emotion;
      if (query_duration > 0.0 && l.duration > 0.0)
        e.duration_similarity = std::max(0.0, 1.0 - std::abs(std::log(query_duration / l.duration)) / std::log(2.0));
      for (std::size_t r = 0; r < e.region_score.size(); ++r) {
        const auto& w = weights.regions[r];
        e.region_score[r] += w.volume * volume + w.pitch * pitch + w.rate * rate + (e.emotion_match ? w.emotion : 0.0) +
                             w.duration * e.duration_similarity;
      }
    }
    e.score = 0.0;
    for (double s : e.region_score) e.score += s / static_cast<double>(e.region_score.size());
    out.push_back(std::move(e));
  }
  // The union of every region's top k.
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(k), out.size());
  std::vector<char> keep(out.size(), 0);
  std::vector<std::size_t> order(out.size());
  for (std::size_t r = 0; r < 4; ++r) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(), [&](std::size_t a, std::size_t b) {
      const double sa = out[a].region_score[r], sb = out[b].region_score[r];
      return sa != sb ? sa > sb : out[a].line_id < out[b].line_id;
    });
    for (std::size_t i = 0; i < n; ++i) keep[order[i]] = 1;
  }
  std::vector<Exemplar> kept;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (keep[i]) kept.push_back(std::move(out[i]));
  out = std::move(kept);
  std::sort(out.begin(), out.end(), [](const Exemplar& a, const Exemplar& b) {
    return a.score != b.score ? a.score > b.score : a.line_id < b.line_id;
  });
  std::unordered_map<std::int64_t, std::size_t> pos;
  for (auto& e : out) {
    const auto& l = *std::lower_bound(lines_.begin(), lines_.end(), e.line_id, [](const Line& a, std::int64_t id) { return a.id < id; });
    e.relative = l.events;
    e.events = warp_events(l.events, l.duration, q.start, q.end);
  }
  return out;
}

}  // namespace t2s
