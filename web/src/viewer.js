// The 3D view: the head.glb (or avatar.glb) of a run (GLTFLoader), its one animation driven by the <audio>
// element's clock (AnimationMixer.setTime every frame), an orbit camera, and optionally a second
// run beside it for before/after comparison.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// One loaded head.glb (or a user's avatar.glb): its scene, mixer and a way to read a morph weight
// at any time without moving the mixer (the track's interpolant). An avatar keeps its own
// animations; ours is the one named "think2sing" (export/avatar.h).
class LoadedHead {
  constructor(gltf) {
    this.scene = gltf.scene;
    this.clip = gltf.animations.find((a) => a.name === 'think2sing') || gltf.animations[0] || null;
    this.mixer = new THREE.AnimationMixer(this.scene);
    if (this.clip) this.mixer.clipAction(this.clip).play();
    this.box = new THREE.Box3().setFromObject(this.scene);
    // morph target name -> {interpolant, index}
    this.morphs = new Map();
    if (!this.clip) return;
    for (const track of this.clip.tracks) {
      if (!track.name.endsWith('.morphTargetInfluences')) continue;
      const { nodeName } = THREE.PropertyBinding.parseTrackName(track.name);
      const node = THREE.PropertyBinding.findNode(this.scene, nodeName);
      let mesh = null;
      node?.traverse((o) => { if (!mesh && o.morphTargetDictionary) mesh = o; });
      if (!mesh) continue;
      const interpolant = track.createInterpolant();
      for (const [name, index] of Object.entries(mesh.morphTargetDictionary)) {
        if (!this.morphs.has(name)) this.morphs.set(name, { interpolant, index, mesh });
      }
    }
  }

  morphWeight(name, t) {
    const m = this.morphs.get(name);
    if (!m) return null;
    const time = Math.min(Math.max(t, 0), this.clip.duration);
    return m.interpolant.evaluate(time)[m.index];
  }

  // The weight the mixer last applied (what is on screen).
  shownMorph(name) {
    const m = this.morphs.get(name);
    return m ? m.mesh.morphTargetInfluences[m.index] : null;
  }

  setTime(t) {
    if (this.clip) this.mixer.setTime(Math.min(Math.max(t, 0), this.clip.duration));
  }
}

export class HeadViewer {
  constructor(canvas, labels) {
    this.canvas = canvas;
    this.labels = labels;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1d2127);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404048, 1.6));
    const key = new THREE.DirectionalLight(0xffffff, 2.2);
    key.position.set(-1, 1, 2);
    this.scene.add(key);
    this.camera = new THREE.PerspectiveCamera(24, 1, 0.01, 20);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = true;
    this.cache = new Map();   // url -> Promise<LoadedHead> (a url names its song, run and file)
    this.slots = { main: null, compare: null };  // {run, head}
    this.time = 0;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.renderer.setAnimationLoop(() => this.frame());
  }

  resize() {
    const w = this.canvas.clientWidth || 480;
    const h = this.canvas.clientHeight || 360;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // The head at `url` (loaded once; run numbers repeat across songs, urls do not).
  head(run, url) {
    if (!this.cache.has(url)) {
      this.cache.set(url, new GLTFLoader().loadAsync(url).then((gltf) => new LoadedHead(gltf)));
      this.cache.get(url).catch(() => this.cache.delete(url));
    }
    return this.cache.get(url);
  }

  // Shows `run` in `slot` ("main" or "compare"; run null = empty).
  async show(slot, run, url) {
    const old = this.slots[slot];
    if (old && old.run === run && old.url === url) return;
    if (old) this.scene.remove(old.head.scene);
    this.slots[slot] = null;
    if (run != null) {
      const head = await this.head(run, url);
      if (this.slots[slot]) this.scene.remove(this.slots[slot].head.scene);
      this.slots[slot] = { run, url, head };
      this.scene.add(head.scene);
    }
    this.layout();
  }

  shownMorph(slot, name) {
    return this.slots[slot] ? this.slots[slot].head.shownMorph(name) : null;
  }

  loaded(slot) {
    return this.slots[slot] ? this.slots[slot].run : null;
  }

  // Side by side when comparing (main on the right), the camera framing what is shown.
  layout() {
    const main = this.slots.main?.head;
    const compare = this.slots.compare?.head;
    const size = new THREE.Vector3();
    (main || compare)?.box.getSize(size);
    const width = Math.max(size.x, 0.15);
    if (main) main.scene.position.set(compare ? width * 0.65 : 0, 0, 0);
    if (compare) compare.scene.position.set(main ? -width * 0.65 : 0, 0, 0);
    const center = new THREE.Vector3();
    (main || compare)?.box.getCenter(center);
    center.x = 0;
    const span = (compare && main ? 2.0 : 1.05) * Math.max(size.x, size.y, 0.15);
    const distance = span / (2 * Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2))) / Math.min(this.camera.aspect, 1);
    this.camera.position.set(center.x + distance * 0.15, center.y + distance * 0.05, center.z + distance);
    this.controls.target.copy(center);
    this.controls.update();
    this.labels.innerHTML = '';
    for (const [slot, side] of [['compare', 'left'], ['main', 'right']]) {
      if (!this.slots[slot] || !(main && compare)) continue;
      const div = document.createElement('div');
      div.className = `label ${side}`;
      div.textContent = `run ${this.slots[slot].run}${slot === 'compare' ? ' (before)' : ' (after)'}`;
      this.labels.appendChild(div);
    }
  }

  setTime(t) {
    this.time = t;
  }

  frame() {
    for (const s of Object.values(this.slots)) s?.head.setTime(this.time);
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
