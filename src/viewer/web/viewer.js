// FW-ORB-SLAM live viewer: reads the server-sent events of mono_fw --viewer
// (message formats: include/fwslam/viewer/viewer_messages.h) and draws the
// maps in 3D with three.js and the current frame with its matched keypoints.
// Only the newest message of each kind is drawn, once per animation frame,
// so a slow page skips updates instead of falling behind.
import * as THREE from 'three';
import { OrbitControls } from '/vendor/OrbitControls.js';

const BACKGROUND = 0x101418;
const OTHER_MAP_COLOUR = 0x5c6670;
const ACTIVE_KEYFRAME_COLOUR = 0x4da3ff;
const CURRENT_CAMERA_COLOUR = 0xff3df2;
const TRAJECTORY_COLOUR = 0x9fd3ff;
const COVISIBILITY_COLOUR = 0x2fbf5a;
const SPANNING_COLOUR = 0xffb347;
const LOOP_COLOUR = 0xff4040;
const MATCH_COLOUR = '#3cff6e';

const container = document.getElementById('view3d');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setClearColor(BACKGROUND, 1);
container.appendChild(renderer.domElement);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(60, 1, 0.01, 1e5);
camera.position.set(0, 5, 10);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = false;

// The maps' world is the first keyframe's camera frame (x right, y down,
// z forward); turned half a turn about x so that "up" (-y) is up on screen.
const world = new THREE.Group();
world.rotation.x = Math.PI;
scene.add(world);
const mapLayer = new THREE.Group();
world.add(mapLayer);
const cameraLayer = new THREE.Group();
world.add(cameraLayer);

const toggles = {};
for (const name of ['covisibility', 'spanning', 'loops', 'keyframes', 'others', 'follow']) {
  toggles[name] = document.getElementById('t-' + name);
  toggles[name].addEventListener('change', () => { applyToggles(); requestRender(); });
}
controls.addEventListener('start', () => { userMoved = true; });
controls.addEventListener('change', requestRender);

let latestFrame = null;   // Newest "frame" message not drawn yet.
let latestMap = null;     // Newest "map" message not drawn yet.
let renderPending = false;
let userMoved = false;
let fitted = false;
let frustumSize = 0.1;
const followOffset = new THREE.Vector3();
const layers = { covisibility: [], spanning: [], loops: [], keyframes: [], others: [] };

// What the tests (and a curious user in the console) can read.
const status = { framesReceived: 0, mapsReceived: 0, framesDrawn: 0, mapsDrawn: 0,
  lastFrame: null, activePoints: 0, imagesShown: 0 };
window.fwViewer = { status, scene, camera, renderer, world, projectActivePoints };

function resize() {
  const width = container.clientWidth, height = container.clientHeight;
  renderer.setSize(width, height);
  camera.aspect = width / Math.max(1, height);
  camera.updateProjectionMatrix();
  requestRender();
}
window.addEventListener('resize', resize);
resize();

function requestRender() {
  if (renderPending) return;
  renderPending = true;
  requestAnimationFrame(draw);
}

function draw() {
  renderPending = false;
  if (latestMap) { drawMaps(latestMap); latestMap = null; status.mapsDrawn++; }
  if (latestFrame) { drawFrame(latestFrame); latestFrame = null; status.framesDrawn++; }
  controls.update();
  renderer.render(scene, camera);
}

// ---- The stream ----
const connection = document.getElementById('connection');
const events = new EventSource('/events');
events.onopen = () => { connection.textContent = 'live'; connection.className = 'live'; };
events.onerror = () => {
  // A run that has ended does not come back: stop asking.
  if (status.lastFrame && status.lastFrame.run !== 'running') events.close();
  connection.textContent = events.readyState === EventSource.CLOSED ? 'closed' : 'reconnecting';
  connection.className = 'closed';
};
events.addEventListener('frame', (event) => {
  latestFrame = JSON.parse(event.data);
  status.framesReceived++;
  requestRender();
});
events.addEventListener('map', (event) => {
  latestMap = JSON.parse(event.data);
  status.mapsReceived++;
  requestRender();
});

// ---- Geometry helpers ----
function disposeGroup(group) {
  for (const child of [...group.children]) {
    group.remove(child);
    child.geometry?.dispose();
    child.material?.dispose();
  }
}

function poseMatrix(pose) {
  const m = new THREE.Matrix4();
  m.compose(new THREE.Vector3(...pose.p), new THREE.Quaternion(...pose.q), new THREE.Vector3(1, 1, 1));
  return m;
}

// A camera frustum in camera coordinates (z forward, 4:3 image), as line segments.
function frustumSegments(size) {
  const w = size, h = 0.75 * size, z = size;
  const c = [0, 0, 0], corners = [[-w, -h, z], [w, -h, z], [w, h, z], [-w, h, z]];
  const segments = [];
  for (let i = 0; i < 4; i++) segments.push(c, corners[i], corners[i], corners[(i + 1) % 4]);
  return segments.map((p) => new THREE.Vector3(...p));
}

function lines(positions, colour, opacity = 1) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  const material = new THREE.LineBasicMaterial({ color: colour, transparent: opacity < 1, opacity });
  return new THREE.LineSegments(geometry, material);
}

// Height (-y) to a blue-green-yellow-red ramp over the 2nd-98th percentile.
function heightColours(points) {
  const n = points.length / 3;
  const heights = new Float32Array(n);
  for (let i = 0; i < n; i++) heights[i] = -points[3 * i + 1];
  const sorted = Float32Array.from(heights).sort();
  const lo = sorted[Math.floor(0.02 * (n - 1))] ?? 0, hi = sorted[Math.floor(0.98 * (n - 1))] ?? 1;
  const colours = new Float32Array(3 * n);
  const colour = new THREE.Color();
  for (let i = 0; i < n; i++) {
    const s = hi > lo ? Math.min(1, Math.max(0, (heights[i] - lo) / (hi - lo))) : 0.5;
    colour.setHSL(0.66 * (1 - s), 0.9, 0.55);
    colours.set([colour.r, colour.g, colour.b], 3 * i);
  }
  return colours;
}

function medianStep(keyframes) {
  const steps = [];
  for (let i = 1; i < keyframes.length; i++) {
    const a = keyframes[i - 1].p, b = keyframes[i].p;
    steps.push(Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
  }
  steps.sort((x, y) => x - y);
  return steps.length ? steps[Math.floor(steps.length / 2)] : 0;
}

// ---- The maps ----
function drawMaps(message) {
  disposeGroup(mapLayer);
  for (const key of Object.keys(layers)) layers[key] = [];
  const active = message.maps.find((m) => m.active);
  if (active && active.keyframes.length > 1) frustumSize = Math.max(1e-3, 0.6 * medianStep(active.keyframes));
  const unit = frustumSegments(frustumSize);
  status.activePoints = 0;
  for (const map of message.maps) {
    const points = new THREE.BufferGeometry();
    points.setAttribute('position', new THREE.Float32BufferAttribute(map.points, 3));
    let pointMaterial;
    if (map.active) {
      points.setAttribute('color', new THREE.Float32BufferAttribute(heightColours(map.points), 3));
      pointMaterial = new THREE.PointsMaterial({ size: 3, sizeAttenuation: false, vertexColors: true });
      status.activePoints = map.points.length / 3;
    } else {
      pointMaterial = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, color: OTHER_MAP_COLOUR });
    }
    const cloud = new THREE.Points(points, pointMaterial);
    cloud.name = map.active ? 'active-points' : 'other-points';
    mapLayer.add(cloud);

    // Keyframe frustums, all of a map in one geometry.
    const frustums = [];
    const byId = new Map();
    for (const keyframe of map.keyframes) {
      byId.set(keyframe.id, keyframe.p);
      const m = poseMatrix(keyframe);
      for (const v of unit) frustums.push(...v.clone().applyMatrix4(m).toArray());
    }
    const keyframes = lines(frustums, map.active ? ACTIVE_KEYFRAME_COLOUR : OTHER_MAP_COLOUR);
    mapLayer.add(keyframes);
    if (!map.active) { layers.others.push(cloud, keyframes); continue; }
    layers.keyframes.push(keyframes);

    // The trajectory: the keyframes in the order they were made.
    const path = new THREE.BufferGeometry().setFromPoints(map.keyframes.map((k) => new THREE.Vector3(...k.p)));
    mapLayer.add(new THREE.Line(path, new THREE.LineBasicMaterial({ color: TRAJECTORY_COLOUR })));

    const edges = (list, stride, colour, opacity, layer) => {
      const positions = [];
      for (let i = 0; i + 1 < list.length; i += stride) {
        const a = byId.get(list[i]), b = byId.get(list[i + 1]);
        if (a && b) positions.push(...a, ...b);
      }
      const object = lines(positions, colour, opacity);
      mapLayer.add(object);
      layers[layer].push(object);
    };
    edges(map.covisibility, 3, COVISIBILITY_COLOUR, 0.35, 'covisibility');
    edges(map.spanning, 2, SPANNING_COLOUR, 0.8, 'spanning');
    edges(map.loops, 2, LOOP_COLOUR, 1, 'loops');
  }
  applyToggles();
  if (!fitted && active && active.points.length > 0) fitView(active);
}

function applyToggles() {
  for (const [layer, objects] of Object.entries(layers)) {
    for (const object of objects) object.visible = toggles[layer].checked;
  }
}

// Looks at the active map from behind and above its first keyframe.
function fitView(map) {
  scene.updateMatrixWorld(true);
  const box = new THREE.Box3().setFromBufferAttribute(new THREE.Float32BufferAttribute(map.points, 3));
  box.applyMatrix4(world.matrixWorld);
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(1e-3, box.getSize(new THREE.Vector3()).length() / 2);
  controls.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(0, 0.9 * radius, 1.4 * radius));
  camera.near = radius / 1000;
  camera.far = radius * 1000;
  camera.updateProjectionMatrix();
  followOffset.copy(camera.position).sub(controls.target);
  fitted = true;
}

// ---- The current frame ----
const frameCanvas = document.getElementById('frame');
const frameContext = frameCanvas.getContext('2d');
const cell = (id) => document.getElementById(id);

function drawFrame(f) {
  status.lastFrame = f;
  cell('c-run').textContent = f.run;
  cell('c-frame').textContent = String(f.frame);
  cell('c-time').textContent = f.t.toFixed(2) + ' s';
  cell('c-state').textContent = f.state;
  cell('c-fps').textContent = f.fps.toFixed(1);
  cell('c-features').textContent = `${f.features} / ${f.matches}`;
  cell('c-flapping').textContent = f.flapping_hz > 0 ? f.flapping_hz.toFixed(2) + ' Hz' : 'none detected';
  cell('c-map').textContent = String(f.map);
  cell('c-keyframes').textContent = `${f.keyframes} / ${f.map_points}`;
  cell('c-maps').textContent = String(f.maps);
  cell('c-loops').textContent = String(f.loops);
  cell('c-merges').textContent = String(f.merges);
  cell('c-inits').textContent = String(f.initializations);
  cell('c-relocs').textContent = String(f.relocalizations);
  if (f.image) showImage(f);
  drawCurrentCamera(f);
}

function showImage(f) {
  const image = new Image();
  image.onload = () => {
    if (frameCanvas.width !== f.image.w || frameCanvas.height !== f.image.h) {
      frameCanvas.width = f.image.w;
      frameCanvas.height = f.image.h;
    }
    frameContext.drawImage(image, 0, 0);
    frameContext.strokeStyle = MATCH_COLOUR;
    frameContext.lineWidth = 1;
    const k = f.keypoints;
    for (let i = 0; i + 1 < k.length; i += 2) {
      frameContext.beginPath();
      frameContext.arc(k[i], k[i + 1], 2.5, 0, 2 * Math.PI);
      frameContext.stroke();
    }
    frameCanvas.dataset.frame = String(f.frame);
    status.imagesShown++;
  };
  image.src = 'data:image/jpeg;base64,' + f.image.jpeg;
}

function drawCurrentCamera(f) {
  disposeGroup(cameraLayer);
  if (!f.camera) return;
  const m = poseMatrix(f.camera);
  const positions = [];
  for (const v of frustumSegments(1.6 * frustumSize)) positions.push(...v.applyMatrix4(m).toArray());
  cameraLayer.add(lines(positions, CURRENT_CAMERA_COLOUR));
  if (toggles.follow.checked && fitted) {
    scene.updateMatrixWorld(true);
    const target = new THREE.Vector3(...f.camera.p).applyMatrix4(world.matrixWorld);
    if (userMoved) followOffset.copy(camera.position).sub(controls.target);
    userMoved = false;
    controls.target.copy(target);
    camera.position.copy(target).add(followOffset);
  }
}

// Screen positions (CSS pixels of the 3D canvas) of up to `limit` active-map
// points in front of the camera: where a screenshot must show them.
function projectActivePoints(limit) {
  const cloud = mapLayer.children.find((c) => c.name === 'active-points');
  if (!cloud) return [];
  scene.updateMatrixWorld(true);
  const positions = cloud.geometry.getAttribute('position');
  const rect = renderer.domElement.getBoundingClientRect();
  const out = [];
  const step = Math.max(1, Math.floor(positions.count / limit));
  const v = new THREE.Vector3();
  for (let i = 0; i < positions.count && out.length < limit; i += step) {
    v.fromBufferAttribute(positions, i).applyMatrix4(cloud.matrixWorld).project(camera);
    if (v.z < -1 || v.z > 1 || Math.abs(v.x) > 0.98 || Math.abs(v.y) > 0.98) continue;
    out.push([(v.x + 1) / 2 * rect.width, (1 - v.y) / 2 * rect.height]);
  }
  return out;
}
