// The studio page: upload a song, watch the head in sync with it, edit its motion subtitles on
// the timeline, regenerate (no reasoning rerun) and compare before/after.
//
// Test hook (used by tests/server/js/studio-e2e.mjs, stable on purpose):
//   window.t2s.state                       the page state below (read-only for callers)
//   await window.t2s.morphWeight(name, t, run = shown run)        morph target weight at t s
//   await window.t2s.meanMorphWeight(names, a, b, run, fps = 30)  mean over [a, b] s and names
//   window.t2s.blockRect(i)                where subtitle i is drawn (page pixels)
//   window.t2s.laneRect(region)            a region's lane: time 0 at x, the song's end at x + width
//   window.t2s.loaded()                    {main, compare}: the runs whose heads are on screen
//   window.t2s.shownMorph(name)            the weight on screen now (main head), for sync checks
import './style.css';
import { api, paths } from './api.js';
import { HeadViewer } from './viewer.js';
import { Timeline } from './timeline.js';
import { loadPeaks } from './waveform.js';

const $ = (id) => document.getElementById(id);

const state = {
  ready: false,
  vocabulary: {},
  song: null,        // GET /api/songs/ID
  run: null,         // the run shown
  compare: null,     // the run shown beside it
  waiting: null,     // the run whose end we wait for
  original: [],      // subtitles of the shown run
  subtitles: [],     // the working copy being edited
  duration: 0,
  issues: [],
  selected: null,
  playing: false,
  time: 0,
};

const audio = $('audio');
const viewer = new HeadViewer($('view'), $('labels'));
const timeline = new Timeline($('timeline'), {
  onSelect: (i) => select(i),
  onEdit: () => edited(),
  onDrag: (i) => { if (i === state.selected) renderBlock(); },
  onSeek: (t) => seek(t),
  onAdd: (region, t) => addBlock(region, t),
});
let events = null;

function message(text, error = false) {
  $('message').textContent = text;
  $('message').className = error ? 'error' : '';
}

// ---- songs and runs ----

async function refreshSongList() {
  const { body } = await api.songs();
  const select = $('songs');
  select.length = 1;
  for (const s of Array.isArray(body) ? body : []) select.add(new Option(`${s.name} (${s.runs} runs)`, s.id));
}

async function upload(e) {
  e.preventDefault();
  const form = new FormData();
  form.append('audio', $('audio-file').files[0]);
  if ($('lyrics-file').files[0]) form.append('lyrics', $('lyrics-file').files[0]);
  if ($('vocals-file').files[0]) form.append('vocals', $('vocals-file').files[0]);
  if ($('avatar-file').files[0]) form.append('avatar', $('avatar-file').files[0]);
  form.append('video', $('video').checked ? '1' : '0');
  $('animate').disabled = true;
  message('uploading…');
  try {
    const { status, body } = await api.upload(form);
    if (status !== 202) return message(body.error || `upload failed (HTTP ${status})`, true);
    message('');
    await openSong(body.id, body.run);
    refreshSongList();
  } finally {
    $('animate').disabled = false;
  }
}

async function openSong(id, waitFor = null) {
  const { status, body } = await api.song(id);
  if (status !== 200) return message(body.error, true);
  state.song = body;
  state.run = state.compare = null;
  state.original = state.subtitles = [];
  state.selected = null;
  history.replaceState(null, '', `${location.search}#song=${id}`);
  $('song-name').textContent = body.name;
  $('hint').hidden = true;
  audio.src = paths.audio(id);
  loadPeaks(paths.audio(id)).then(({ peaks }) => timeline.set({ peaks })).catch(() => {});
  if (events) events.close();
  events = new EventSource(paths.events(id));
  events.addEventListener('state', (e) => runChanged(JSON.parse(e.data)));
  events.addEventListener('progress', (e) => runChanged(JSON.parse(e.data)));
  const done = body.runs.filter((r) => r.state === 'done');
  const pending = body.runs.find((r) => r.state === 'queued' || r.state === 'running');
  state.waiting = waitFor ?? pending?.run ?? null;
  renderRuns();
  if (done.length) await showRun(done[done.length - 1].run);
}

function runChanged(run) {
  if (!state.song) return;
  const i = state.song.runs.findIndex((r) => r.run === run.run);
  if (i >= 0) state.song.runs[i] = run;
  else state.song.runs.push(run);
  renderRuns();
  if (run.run !== state.waiting) return;
  if (run.state === 'done') {
    state.waiting = null;
    showRun(run.run, run.kind === 'regenerate' ? run.from : null);
  } else if (run.state === 'failed') {
    state.waiting = null;
    renderRuns();
  }
}

function renderRuns() {
  const runs = state.song?.runs || [];
  const done = runs.filter((r) => r.state === 'done');
  for (const [id, current, none] of [['run', state.run, false], ['compare', state.compare, true]]) {
    const select = $(id);
    select.length = 0;
    if (none) select.add(new Option('(none)', ''));
    for (const r of done) select.add(new Option(`${r.run}: ${r.kind}${r.from ? ` of ${r.from}` : ''}`, r.run));
    select.value = current ?? '';
  }
  const active = runs.find((r) => r.run === state.waiting);
  $('progress').hidden = !active;
  if (active) {
    const stage = active.state === 'queued' ? 'queued' : `${active.kind} run ${active.run}: ${active.stage || 'starting'}`;
    $('progress-label').textContent = active.total ? `${stage} ${active.step}/${active.total}` : stage;
    $('progress-bar').value = active.total ? active.step / active.total : 0;
  }
  const failed = [...runs].reverse().find((r) => r.state === 'failed');
  const shownAfterFailure = failed && done.some((r) => r.run > failed.run);
  $('job-error').hidden = !failed || shownAfterFailure;
  if (failed) $('job-error').textContent = `run ${failed.run} failed: ${failed.error}`;
  renderButtons();
}

async function showRun(run, compare = state.compare) {
  const id = state.song.id;
  const [subs, analysis] = await Promise.all([api.subtitles(id, run), api.analysis(id, run)]);
  if (subs.status !== 200) return message(subs.body.error, true);
  state.run = run;
  state.compare = compare && compare !== run ? compare : null;
  state.original = subs.body.subtitles;
  state.subtitles = structuredClone(state.original);
  state.duration = subs.body.duration > 0 ? subs.body.duration : audio.duration || 0;
  state.selected = null;
  state.issues = [];
  const lines = analysis.status === 200 ? analysis.body.lines || [] : [];
  timeline.set({ duration: state.duration, lines, subtitles: state.subtitles, selected: null, invalid: new Set() });
  $('seek').max = state.duration;
  renderRuns();
  renderBlock();
  renderIssues();
  renderDownloads();
  await Promise.all([
    viewer.show('main', run, paths.file(id, run, shownFile(run))),
    viewer.show('compare', state.compare, state.compare ? paths.file(id, state.compare, shownFile(state.compare)) : null),
  ]);
}

function renderDownloads() {
  const box = $('downloads');
  box.innerHTML = '';
  const run = state.song?.runs.find((r) => r.run === state.run);
  if (!run) return;
  const names = { 'motion.npz': 'npz', 'head.glb': 'glb', 'avatar.glb': 'avatar glb', 'livelink.csv': 'Live Link CSV', 'subtitles.srt': 'SRT', 'preview.mp4': 'MP4' };
  for (const [file, label] of Object.entries(names)) {
    if (!run.files.includes(file)) continue;
    const a = document.createElement('a');
    a.href = paths.file(state.song.id, run.run, file, true);
    a.textContent = label;
    a.download = file;
    box.appendChild(a);
  }
}

// ---- editing ----

function select(i) {
  state.selected = i;
  timeline.set({ selected: i });
  renderBlock();
}

function renderBlock() {
  const s = state.subtitles[state.selected];
  $('block').hidden = !s;
  if (!s) return;
  $('block-title').textContent = `${s.region} block ${state.selected + 1}`;
  $('block-start').value = s.start.toFixed(2);
  $('block-end').value = s.end.toFixed(2);
  const select = $('block-description');
  select.length = 0;
  const choices = state.vocabulary[s.region] || [];
  if (!choices.includes(s.description)) {
    const meaning = s.canonical ? ` (= ${s.canonical})` : ' (outside the vocabulary)';
    select.add(new Option(`${s.description}${meaning}`, s.description));
  }
  for (const d of choices) select.add(new Option(d, d));
  select.value = s.description;
}

function edited() {
  timeline.set({ subtitles: state.subtitles });
  renderBlock();
  validateSoon();
  renderButtons();
}

function addBlock(region, t) {
  const start = Math.max(0, Math.min(t, state.duration - 1));
  state.subtitles.push({ start: +start.toFixed(2), end: +Math.min(start + 1, state.duration).toFixed(2), region,
                         description: (state.vocabulary[region] || [''])[0] });
  select(state.subtitles.length - 1);
  edited();
}

let validateTimer = null;
function validateSoon() {
  clearTimeout(validateTimer);
  validateTimer = setTimeout(validate, 120);
}

async function validate() {
  const subtitles = state.subtitles;
  const { status, body } = await api.validate(subtitles, state.duration);
  if (subtitles !== state.subtitles) return;
  state.issues = status === 200 ? body.issues : [{ index: -1, region: '', message: body.error }];
  timeline.set({ invalid: new Set(state.issues.map((i) => i.index)) });
  renderIssues();
  renderButtons();
}

function renderIssues() {
  const ul = $('issues');
  ul.innerHTML = '';
  for (const issue of state.issues) {
    const li = document.createElement('li');
    li.textContent = issue.index >= 0 ? `block ${issue.index + 1} (${issue.region}): ${issue.message}` : issue.message;
    if (issue.index >= 0) li.addEventListener('click', () => select(issue.index));
    ul.appendChild(li);
  }
}

function dirty() {
  return JSON.stringify(state.subtitles) !== JSON.stringify(state.original);
}

function renderButtons() {
  const loaded = state.run != null;
  $('regenerate').disabled = !loaded || !dirty() || state.issues.length > 0 || state.waiting != null;
  $('revert').disabled = !loaded || !dirty();
  $('add-block').disabled = !loaded;
  $('play').disabled = !state.song;
  $('seek').disabled = !state.song;
}

async function regenerate() {
  $('regenerate').disabled = true;
  const { status, body } = await api.regenerate(state.song.id, state.subtitles, state.run, $('video').checked);
  if (status === 400 && body.issues) {
    state.issues = body.issues;
    timeline.set({ invalid: new Set(state.issues.map((i) => i.index)) });
    renderIssues();
  }
  if (status !== 202) return message(body.error || `HTTP ${status}`, true);
  message('');
  state.waiting = body.run;
  renderRuns();
}

// ---- transport ----

function seek(t) {
  audio.currentTime = t;
  state.time = t;
}

function tick() {
  state.time = audio.currentTime || 0;
  state.playing = !audio.paused;
  viewer.setTime(state.time);
  timeline.time = state.time;
  timeline.draw();
  if (document.activeElement !== $('seek')) $('seek').value = state.time;
  $('time').textContent = `${state.time.toFixed(2)} / ${(state.duration || audio.duration || 0).toFixed(2)} s`;
  $('play').textContent = audio.paused ? 'Play' : 'Pause';
  requestAnimationFrame(tick);
}

// ---- wiring ----

$('upload').addEventListener('submit', upload);
$('songs').addEventListener('change', (e) => e.target.value && openSong(e.target.value));
$('run').addEventListener('change', (e) => showRun(Number(e.target.value)));
$('compare').addEventListener('change', (e) => {
  state.compare = e.target.value ? Number(e.target.value) : null;
  const id = state.song.id;
  viewer.show('compare', state.compare, state.compare ? paths.file(id, state.compare, shownFile(state.compare)) : null);
});
$('play').addEventListener('click', () => (audio.paused ? audio.play() : audio.pause()));
$('seek').addEventListener('input', (e) => seek(Number(e.target.value)));
$('block-description').addEventListener('change', (e) => {
  const s = state.subtitles[state.selected];
  s.description = e.target.value;
  s.canonical = e.target.value;
  edited();
});
for (const [input, key] of [['block-start', 'start'], ['block-end', 'end']]) {
  $(input).addEventListener('change', (e) => {
    const v = Number(e.target.value);
    if (Number.isFinite(v)) state.subtitles[state.selected][key] = v;
    edited();
  });
}
$('block-delete').addEventListener('click', () => {
  state.subtitles.splice(state.selected, 1);
  select(null);
  edited();
});
$('add-block').addEventListener('click', () => addBlock($('add-region').value, state.time));
$('revert').addEventListener('click', () => {
  state.subtitles = structuredClone(state.original);
  state.issues = [];
  select(null);
  edited();
});
$('regenerate').addEventListener('click', regenerate);

// The file the 3D view shows for a run: the user's avatar driven (avatar.glb) when the song has
// one, else the built-in head (head.glb).
function shownFile(run) {
  const r = state.song?.runs.find((x) => x.run === run);
  return r && r.files.includes('avatar.glb') ? 'avatar.glb' : 'head.glb';
}

async function heads(run) {
  run = run ?? state.run;
  return viewer.head(run, paths.file(state.song.id, run, shownFile(run)));
}

window.t2s = {
  state,
  async morphWeight(name, t, run) {
    return (await heads(run)).morphWeight(name, t);
  },
  async meanMorphWeight(names, a, b, run, fps = 30) {
    const head = await heads(run);
    let sum = 0, n = 0;
    for (let t = a; t <= b; t += 1 / fps) {
      for (const name of names) {
        const w = head.morphWeight(name, t);
        if (w == null) throw new Error(`no morph target ${name}`);
        sum += w;
        ++n;
      }
    }
    return n ? sum / n : 0;
  },
  blockRect: (i) => timeline.blockRect(i),
  laneRect: (region) => timeline.laneRect(region),
  loaded: () => ({ main: viewer.loaded('main'), compare: viewer.loaded('compare') }),
  shownMorph: (name) => viewer.shownMorph('main', name),
};

(async () => {
  const [status, vocabulary] = await Promise.all([api.status(), api.vocabulary()]);
  if (status.status !== 200) return message(status.body.error, true);
  state.vocabulary = vocabulary.body;
  await refreshSongList();
  const m = location.hash.match(/song=([0-9a-f]{16})/);
  if (m) await openSong(m[1]);
  renderButtons();
  requestAnimationFrame(tick);
  state.ready = true;
})();
