// The studio end to end in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core from tests/export/js): a job that fails shows its error; upload a song, wait
// for the job (download links), play; an invalid edit shows the validator's message; drag an edge
// to retime, add and delete a block; then edit one mouth block to `smile strongly`, regenerate and
// check through the page (window.t2s, see web/src/main.js) that the mouthSmile morph weight
// inside the edited interval rose by at least 0.3 (issue 18).
// Then a second song with the user's avatar (AVATAR, a .glb): the view shows avatar.glb driven,
// its jawOpen on screen the animation's at the audio's time.
//   node studio-e2e.mjs URL SONG LYRICS OUTDIR AVATAR
// Writes OUTDIR/NN-step.png screenshots and OUTDIR/result.json; exit 0 = every check passed.
import { createRequire } from 'node:module';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
// One copy of playwright-core in the repository: the export checks'.
const require = createRequire(join(here, '..', '..', 'export', 'js', 'package.json'));
const { chromium } = require('playwright-core');

const [url, song, lyrics, out, avatar] = process.argv.slice(2);
if (!url || !song || !lyrics || !out || !avatar) {
  console.error('usage: node studio-e2e.mjs URL SONG LYRICS OUTDIR AVATAR');
  process.exit(2);
}
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.error(`studio-e2e: ${chromiumPath} not found: install it with 'apt-get install -y chromium' (scripts/setup.sh)`);
  process.exit(3);
}
mkdirSync(out, { recursive: true });

const JOB_MS = 600000;
const result = { steps: [] };
let shot = 0;
let tab;
async function step(name) {
  shot += 1;
  const file = join(out, `${String(shot).padStart(2, '0')}-${name}.png`);
  await tab.screenshot({ path: file, fullPage: true });
  result.steps.push(name);
  console.log(`studio-e2e: ${name}`);
}
function window_ok(block, [a, b]) {
  return block.start >= a - 0.01 && block.end <= b + 0.01 && block.end > block.start;
}
function check(ok, what) {
  if (!ok) throw new Error(`check failed: ${what}`);
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  timeout: 90000,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--use-angle=swiftshader',
         '--enable-unsafe-swiftshader', '--autoplay-policy=no-user-gesture-required'],
});
let status = 0;
try {
  tab = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  tab.on('pageerror', (e) => errors.push(String(e)));
  tab.on('console', (m) => { if (/Content Security Policy/.test(m.text())) errors.push(m.text()); });
  await tab.goto(url);
  await tab.waitForFunction(() => window.t2s?.state.ready === true, null, { timeout: 60000 });
  await step('open');

  // a job that fails (WAV header, nothing decodable): its error shows on the page
  const broken = join(out, 'broken.wav');
  writeFileSync(broken, Buffer.concat([Buffer.from('RIFF\x24\x08\x00\x00WAVEfmt ', 'latin1'), Buffer.alloc(64, 7)]));
  await tab.setInputFiles('#audio-file', broken);
  await tab.click('#animate');
  await tab.waitForFunction(() => !document.querySelector('#job-error').hidden, null, { timeout: JOB_MS });
  result.failed_job_message = await tab.$eval('#job-error', (e) => e.textContent);
  check(/error: /.test(result.failed_job_message), `the failed job's error message is shown (${result.failed_job_message})`);
  check(!/\/songs\//.test(result.failed_job_message), `the message names no server path (${result.failed_job_message})`);
  await step('failed-job');

  // upload and run
  await tab.setInputFiles('#audio-file', song);
  await tab.setInputFiles('#lyrics-file', lyrics);
  await tab.click('#animate');
  await tab.waitForFunction(() => window.t2s.state.run === 1 && window.t2s.loaded().main === 1, null, { timeout: JOB_MS });
  const downloads = await tab.$$eval('#downloads a', (as) => as.map((a) => a.textContent));
  for (const d of ['npz', 'glb', 'Live Link CSV', 'SRT', 'MP4']) check(downloads.includes(d), `download link ${d} (have ${downloads})`);
  const glb = await tab.$eval('#downloads a[download="head.glb"]', (a) => fetch(a.href).then((r) => [r.status, r.headers.get('content-disposition')]));
  check(glb[0] === 200 && /attachment/.test(glb[1] || ''), `head.glb download answers 200 as an attachment (${glb})`);
  await step('animated');

  // play for a moment, then pause
  await tab.click('#play');
  await tab.waitForFunction(() => window.t2s.state.time > 1.0, null, { timeout: 30000 });
  await tab.click('#play');
  await tab.waitForFunction(() => !window.t2s.state.playing, null, { timeout: 5000 });
  await tab.waitForTimeout(200);  // a few frames at the paused time
  const played = await tab.evaluate(async () => {
    const t = window.t2s.state.time;
    return { time: t, audio: document.querySelector('#audio').currentTime,
             shown: window.t2s.shownMorph('mouthSmileLeft'), expected: await window.t2s.morphWeight('mouthSmileLeft', t) };
  });
  result.played_to = played.time;
  check(Math.abs(played.time - played.audio) < 1e-6, `the page's clock is the audio's (${JSON.stringify(played)})`);
  check(played.shown !== null && Math.abs(played.shown - played.expected) < 1e-4,
        `the head on screen shows the animation at the audio's time (${JSON.stringify(played)})`);
  await step('played');

  // the mouth block (at least 1 s long, not already a strong smile) with the least smile in run 1
  const pick = await tab.evaluate(async () => {
    const names = ['mouthSmileLeft', 'mouthSmileRight'];
    let best = null;
    for (const [i, s] of window.t2s.state.subtitles.entries()) {
      if (s.region !== 'mouth' || s.end - s.start < 1.0 || s.canonical === 'smile strongly') continue;
      const smile = await window.t2s.meanMorphWeight(names, s.start + 0.3, s.end - 0.3, 1);
      if (!best || smile < best.smile) best = { index: i, start: s.start, end: s.end, description: s.description, smile };
    }
    return best;
  });
  check(pick, 'run 1 has a mouth block of at least 1 s that is not a strong smile yet');
  result.block = pick;
  let rect = await tab.evaluate((i) => window.t2s.blockRect(i), pick.index);
  await tab.mouse.click(rect.x + rect.width / 2, rect.y + rect.height / 2);
  await tab.waitForFunction((i) => window.t2s.state.selected === i, pick.index, { timeout: 5000 });
  await step('selected');

  // an invalid edit: the end before the start; the validator's message is shown, regenerate is off
  await tab.fill('#block-end', String((pick.start - 0.2).toFixed(2)));
  await tab.press('#block-end', 'Enter');
  await tab.waitForFunction(() => document.querySelectorAll('#issues li').length > 0, null, { timeout: 10000 });
  result.invalid_message = await tab.$eval('#issues li', (li) => li.textContent);
  check(await tab.$eval('#regenerate', (b) => b.disabled), 'regenerate is disabled while the edit is invalid');
  await step('invalid-edit');
  await tab.click('#revert');
  await tab.waitForFunction(() => document.querySelectorAll('#issues li').length === 0, null, { timeout: 10000 });

  // retime by dragging the block's right edge 40 px to the left, then undo (the block's place
  // again: the issue list that came and went may have moved the timeline)
  rect = await tab.evaluate((i) => window.t2s.blockRect(i), pick.index);
  await tab.mouse.move(rect.x + rect.width - 1, rect.y + rect.height / 2);
  await tab.mouse.down();
  await tab.mouse.move(rect.x + rect.width - 21, rect.y + rect.height / 2, { steps: 4 });
  await tab.mouse.move(rect.x + rect.width - 41, rect.y + rect.height / 2, { steps: 4 });
  await tab.mouse.up();
  const dragged = await tab.evaluate((i) => window.t2s.state.subtitles[i], pick.index);
  check(dragged.start === pick.start && dragged.end < pick.end - 0.2, `dragging the end edge retimed the block (${JSON.stringify(dragged)})`);
  await step('retimed');
  await tab.click('#revert');

  // add a block (double-click an empty stretch of the eyes lane), then delete it
  const count = await tab.evaluate(() => window.t2s.state.subtitles.length);
  const gap = await tab.evaluate(() => {
    const eyes = window.t2s.state.subtitles.filter((s) => s.region === 'eyes').sort((a, b) => a.start - b.start);
    let from = 0;
    for (const s of eyes) {
      if (s.start - from > 2) return [from, s.start];
      from = s.end;
    }
    return [from, window.t2s.state.duration];
  });
  check(gap[1] - gap[0] > 2, `the eyes lane has an empty stretch of 2 s (${gap})`);
  const lane = await tab.evaluate(() => window.t2s.laneRect('eyes'));
  const duration = await tab.evaluate(() => window.t2s.state.duration);
  const tx = (t) => lane.x + (t / duration) * lane.width;
  await tab.mouse.dblclick(tx((gap[0] + gap[1]) / 2 - 0.5), lane.y + lane.height / 2);
  await tab.waitForFunction((n) => window.t2s.state.subtitles.length === n + 1, count, { timeout: 5000 });
  const added = await tab.evaluate(() => window.t2s.state.subtitles[window.t2s.state.selected]);
  check(added.region === 'eyes' && window_ok(added, gap), `a block was added to the eyes lane (${JSON.stringify(added)})`);
  await step('added');
  await tab.click('#block-delete');
  await tab.waitForFunction((n) => window.t2s.state.subtitles.length === n, count, { timeout: 5000 });
  check(await tab.$eval('#revert', (b) => b.disabled), 'after add + delete the subtitles are as they were');

  // the edit: smile strongly
  await tab.mouse.click(rect.x + rect.width / 2, rect.y + rect.height / 2);
  await tab.waitForFunction((i) => window.t2s.state.selected === i, pick.index, { timeout: 5000 });
  await tab.selectOption('#block-description', 'smile strongly');
  await tab.waitForFunction(() => !document.querySelector('#regenerate').disabled, null, { timeout: 10000 });
  await step('edited');

  await tab.uncheck('#video');
  await tab.click('#regenerate');
  await tab.waitForFunction(() => window.t2s.state.run === 2 && window.t2s.loaded().main === 2 && window.t2s.loaded().compare === 1,
                            null, { timeout: JOB_MS });
  const edited = await tab.evaluate((p) => window.t2s.state.subtitles.find(
    (s) => s.region === 'mouth' && Math.abs(s.start - p.start) < 0.01 && Math.abs(s.end - p.end) < 0.01), pick);
  check(edited && edited.description === 'smile strongly', `run 2 used the edit (${JSON.stringify(edited)})`);
  await tab.evaluate((t) => { document.querySelector('#audio').currentTime = t; }, (pick.start + pick.end) / 2);
  await tab.waitForTimeout(300);
  await step('regenerated');

  const [before, after] = await tab.evaluate(async (p) => {
    const names = ['mouthSmileLeft', 'mouthSmileRight'];
    return [await window.t2s.meanMorphWeight(names, p.start + 0.3, p.end - 0.3, 1),
            await window.t2s.meanMorphWeight(names, p.start + 0.3, p.end - 0.3, 2)];
  }, pick);
  result.mouth_smile_before = before;
  result.mouth_smile_after = after;
  console.log(`studio-e2e: mean mouthSmile over ${pick.start}-${pick.end} s: ${before.toFixed(3)} -> ${after.toFixed(3)}`);
  // issue 18: a smile edit raises the block's mean mouthSmile by at least 0.3
  check(after >= before + 0.3, `mouthSmile rose by at least 0.3 inside the edited interval (${before} -> ${after})`);

  // a second song with the user's avatar: the view shows it driven
  const first = await tab.evaluate(() => window.t2s.state.song.id);
  await tab.setInputFiles('#audio-file', song);
  await tab.setInputFiles('#lyrics-file', lyrics);
  await tab.setInputFiles('#avatar-file', avatar);
  await tab.click('#animate');
  await tab.waitForFunction((id) => window.t2s.state.song.id !== id && window.t2s.state.run === 1 && window.t2s.loaded().main === 1,
                            first, { timeout: JOB_MS });
  const avatarDownloads = await tab.$$eval('#downloads a', (as) => as.map((a) => a.textContent));
  check(avatarDownloads.includes('avatar glb'), `download link avatar glb (have ${avatarDownloads})`);
  await tab.evaluate(() => { document.querySelector('#audio').currentTime = 2.0; });
  await tab.waitForTimeout(300);
  const jaw = await tab.evaluate(async () => {
    const t = window.t2s.state.time;
    return { time: t, shown: window.t2s.shownMorph('jawOpen'), expected: await window.t2s.morphWeight('jawOpen', t),
             smile: window.t2s.shownMorph('mouthSmileLeft') };
  });
  result.avatar_jaw = jaw;
  check(jaw.shown !== null && Math.abs(jaw.shown - jaw.expected) < 1e-4, `the avatar on screen plays its jawOpen (${JSON.stringify(jaw)})`);
  check(jaw.smile === null, `the avatar is the user's (its targets keep their names, mouthSmile_L): ${JSON.stringify(jaw)}`);
  await step('avatar');

  result.page_errors = errors;
  check(errors.length === 0, `no page errors (${errors})`);
} catch (e) {
  console.error('studio-e2e: ' + (e && e.stack ? e.stack : e));
  result.error = String(e);
  if (tab) await tab.screenshot({ path: join(out, 'failure.png'), fullPage: true }).catch(() => {});
  status = 1;
} finally {
  writeFileSync(join(out, 'result.json'), JSON.stringify(result, null, 2));
  await browser.close();
}
process.exit(status);
