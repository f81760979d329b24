// Peaks of the song for the timeline: decoded in the browser (Web Audio), |max| per 10 ms.
export async function loadPeaks(url) {
  const res = await fetch(url, { credentials: 'same-origin' });
  if (!res.ok) throw new Error(`HTTP ${res.status}`);
  const bytes = await res.arrayBuffer();
  const rate = 8000;
  const audio = await new OfflineAudioContext(1, rate, rate).decodeAudioData(bytes);
  const data = audio.getChannelData(0);
  const hop = Math.max(1, Math.round(audio.sampleRate / 100));
  const peaks = new Float32Array(Math.ceil(data.length / hop));
  let top = 1e-6;
  for (let i = 0; i < peaks.length; ++i) {
    let m = 0;
    for (let j = i * hop; j < Math.min(data.length, (i + 1) * hop); ++j) m = Math.max(m, Math.abs(data[j]));
    peaks[i] = m;
    top = Math.max(top, m);
  }
  for (let i = 0; i < peaks.length; ++i) peaks[i] /= top;
  return { peaks, duration: audio.duration };
}
