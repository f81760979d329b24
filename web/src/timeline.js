// The timeline: the song's waveform, its lyric lines, and one lane per face region with the
// motion subtitles as blocks. Pointer editing: click a block to select it, drag an edge to
// retime, drag the middle to move, double-click an empty lane to add a block; anywhere else
// seeks. Edits are reported through callbacks; the owner validates and redraws.
export const REGIONS = ['eyebrows', 'eyes', 'mouth', 'neck'];
const COLORS = { eyebrows: '#c9a227', eyes: '#3d9be9', mouth: '#e0607e', neck: '#57b36b' };
const EDGE_PX = 6;
const MIN_BLOCK_S = 0.05;

export class Timeline {
  // callbacks: onSelect(index|null), onEdit(), onSeek(t), onAdd(region, t)
  constructor(canvas, callbacks) {
    this.canvas = canvas;
    this.cb = callbacks;
    this.duration = 0;
    this.peaks = null;       // Float32Array of |max| per 10 ms
    this.lines = [];         // {start, end, text}
    this.subtitles = [];     // {start, end, region, description}
    this.invalid = new Set();  // indices with validator issues
    this.selected = null;
    this.time = 0;
    this.drag = null;
    this.layoutRows();
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('dblclick', (e) => this.dblclick(e));
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  layoutRows() {
    this.rows = { wave: [0, 56], lyrics: [56, 24] };
    let y = 84;
    for (const r of REGIONS) {
      this.rows[r] = [y, 30];
      y += 32;
    }
    this.height = y + 14;  // + time ruler
  }

  set(data) {
    Object.assign(this, data);
    this.draw();
  }

  x(t) { return 80 + (t / (this.duration || 1)) * (this.width() - 90); }
  t(x) { return Math.min(Math.max(((x - 80) / (this.width() - 90)) * (this.duration || 1), 0), this.duration || 0); }
  width() { return this.canvas.clientWidth || 800; }

  // The block under a point: {index, part: 'start'|'end'|'body'} or null; region lane or null.
  hit(px, py) {
    const lane = REGIONS.find((r) => py >= this.rows[r][0] && py < this.rows[r][0] + this.rows[r][1]) || null;
    if (!lane) return { lane: null, block: null };
    for (let i = this.subtitles.length - 1; i >= 0; --i) {
      const s = this.subtitles[i];
      if (s.region !== lane) continue;
      const x0 = this.x(s.start), x1 = this.x(s.end);
      if (px < x0 - EDGE_PX || px > x1 + EDGE_PX) continue;
      const part = Math.abs(px - x0) <= EDGE_PX ? 'start' : Math.abs(px - x1) <= EDGE_PX ? 'end' : px > x0 && px < x1 ? 'body' : null;
      if (part) return { lane, block: { index: i, part } };
    }
    return { lane, block: null };
  }

  // Where block `index` is drawn, in page (CSS) pixels: for tests and accessibility tools.
  blockRect(index) {
    const s = this.subtitles[index];
    if (!s) return null;
    const r = this.canvas.getBoundingClientRect();
    const [y, h] = this.rows[s.region];
    return { x: r.left + this.x(s.start), y: r.top + y, width: this.x(s.end) - this.x(s.start), height: h };
  }

  // A lane's drawing area (time 0 at x, the end at x + width), in page (CSS) pixels.
  laneRect(region) {
    const r = this.canvas.getBoundingClientRect();
    const [y, h] = this.rows[region];
    return { x: r.left + this.x(0), y: r.top + y, width: this.x(this.duration) - this.x(0), height: h };
  }

  point(e) {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  down(e) {
    const [px, py] = this.point(e);
    const { block } = this.hit(px, py);
    if (!block) {
      this.cb.onSeek(this.t(px));
      return;
    }
    const s = this.subtitles[block.index];
    this.canvas.setPointerCapture(e.pointerId);
    this.drag = { ...block, x0: px, start: s.start, end: s.end, moved: false };
    if (this.selected !== block.index) {
      this.selected = block.index;
      this.cb.onSelect(block.index);
    }
    this.draw();
  }

  move(e) {
    const [px, py] = this.point(e);
    if (!this.drag) {
      const { block } = this.hit(px, py);
      this.canvas.style.cursor = !block ? 'default' : block.part === 'body' ? 'grab' : 'ew-resize';
      return;
    }
    const d = this.drag;
    const dt = this.t(px) - this.t(d.x0);
    if (Math.abs(px - d.x0) < 2 && !d.moved) return;
    d.moved = true;
    const s = this.subtitles[d.index];
    const round = (v) => Math.round(v * 100) / 100;
    if (d.part === 'start') s.start = round(Math.min(Math.max(0, d.start + dt), s.end - MIN_BLOCK_S));
    else if (d.part === 'end') s.end = round(Math.max(Math.min(this.duration, d.end + dt), s.start + MIN_BLOCK_S));
    else {
      const len = d.end - d.start;
      s.start = round(Math.min(Math.max(0, d.start + dt), this.duration - len));
      s.end = round(s.start + len);
    }
    this.draw();
    this.cb.onDrag?.(d.index);
  }

  up(e) {
    if (!this.drag) return;
    const moved = this.drag.moved;
    this.drag = null;
    if (moved) this.cb.onEdit();
  }

  dblclick(e) {
    const [px, py] = this.point(e);
    const { lane, block } = this.hit(px, py);
    if (lane && !block) this.cb.onAdd(lane, this.t(px));
  }

  draw() {
    const c = this.canvas;
    const w = this.width();
    const dpr = window.devicePixelRatio || 1;
    c.style.height = `${this.height}px`;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(this.height * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(this.height * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#15181d';
    g.fillRect(0, 0, w, this.height);
    g.font = '12px system-ui, sans-serif';
    g.textBaseline = 'middle';
    // row names
    g.fillStyle = '#8a93a0';
    const names = { wave: 'audio', lyrics: 'lyrics', eyebrows: 'eyebrows', eyes: 'eyes', mouth: 'mouth', neck: 'neck' };
    for (const [row, [y, h]] of Object.entries(this.rows)) g.fillText(names[row], 8, y + h / 2);
    if (!this.duration) return;
    // waveform
    const [wy, wh] = this.rows.wave;
    if (this.peaks) {
      g.fillStyle = '#4a5566';
      const n = this.peaks.length;
      for (let x = 80; x < w - 10; ++x) {
        const a = Math.floor((this.t(x) / this.duration) * n), b = Math.max(a + 1, Math.floor((this.t(x + 1) / this.duration) * n));
        let m = 0;
        for (let i = a; i < b && i < n; ++i) m = Math.max(m, this.peaks[i]);
        const hgt = Math.max(1, m * (wh - 6));
        g.fillRect(x, wy + wh / 2 - hgt / 2, 1, hgt);
      }
    }
    // lyric lines
    const [ly, lh] = this.rows.lyrics;
    for (const line of this.lines) {
      if (!(line.start >= 0) || !(line.end > line.start)) continue;
      const x0 = this.x(line.start), x1 = this.x(line.end);
      g.fillStyle = '#2a3039';
      g.fillRect(x0, ly + 2, x1 - x0, lh - 4);
      g.save();
      g.beginPath();
      g.rect(x0, ly, x1 - x0, lh);
      g.clip();
      g.fillStyle = '#c8ced6';
      g.fillText(line.text, x0 + 4, ly + lh / 2);
      g.restore();
    }
    // lanes and blocks
    for (const r of REGIONS) {
      const [y, h] = this.rows[r];
      g.fillStyle = '#1b1f25';
      g.fillRect(80, y, w - 90, h);
    }
    this.subtitles.forEach((s, i) => {
      const [y, h] = this.rows[s.region];
      const x0 = this.x(s.start), x1 = this.x(s.end);
      g.fillStyle = COLORS[s.region];
      g.globalAlpha = i === this.selected ? 1 : 0.72;
      g.fillRect(x0, y + 2, Math.max(2, x1 - x0), h - 4);
      g.globalAlpha = 1;
      if (this.invalid.has(i) || i === this.selected) {
        g.strokeStyle = this.invalid.has(i) ? '#ff3b3b' : '#ffffff';
        g.lineWidth = 2;
        g.strokeRect(x0 + 1, y + 3, Math.max(2, x1 - x0) - 2, h - 6);
      }
      g.save();
      g.beginPath();
      g.rect(x0, y, x1 - x0, h);
      g.clip();
      g.fillStyle = '#101215';
      g.fillText(s.description, x0 + 4, y + h / 2);
      g.restore();
    });
    // time ruler
    g.fillStyle = '#8a93a0';
    const step = this.duration > 120 ? 10 : this.duration > 30 ? 5 : 1;
    for (let t = 0; t <= this.duration; t += step) {
      const x = this.x(t);
      g.fillRect(x, this.height - 14, 1, 4);
      if ((t / step) % (step === 1 ? 2 : 1) === 0) g.fillText(`${t}s`, x + 2, this.height - 6);
    }
    // playhead
    g.fillStyle = '#ffffff';
    g.fillRect(this.x(this.time), 0, 1.5, this.height - 14);
  }
}
