// aniclipart studio — the page (plain ES module, no framework, no network beyond the studio server).
// The HTTP API it speaks is described in docs/studio.md.
//
// Element ids and data attributes (stable: tests/studio/browser/studio_browser_test.mjs relies on them):
//   header tabs      #mode-open #mode-rig #mode-pose #mode-animate #mode-results   (body[data-mode] = current)
//   banners          #error (its text in #error-text; hidden when empty), #model-notice (model missing)
//   stage            #stage (data-project = current project id, data-rig-busy = rig requests in flight,
//                    data-pose-busy = "1" while a pose request or its picture is pending), #picture (the
//                    clipart <img>, data-kind = "source" | "pose"), #overlay (<svg viewBox="0 0 256 256">)
//   overlay          path.mesh, line.bone[data-index=b], circle.keypoint[data-index=i] (class "selected"
//                    when selected), text.label[data-index=i]
//   under the stage  #messages (li.warning / li.note), #pose-ms (server time of the last pose)
//   Open             #drop-zone, #file-input, #load-example, #project-list (button.project[data-id])
//   Rig              #tool-move #tool-add-keypoint #tool-add-bone, #delete-keypoint, #delete-bone,
//                    #keypoint-name, #template, #max-area, #min-angle, #rho, #rebuild, #auto-rig,
//                    #undo, #redo, #save-rig (download link), #load-rig + #rig-file-input, #keypoint-list
//   Pose             #pose-method, #pose-reset, #pose-ms-panel
//   Animate          #run-form: #prompt #frames #steps #seed #deformation #trajectory #loss,
//                    #advanced (details): #render-size #loop-count; #start-run; #queue (li.queued[data-id]),
//                    #run-list: .run[data-id][data-status] with .run-status .run-step .run-loss .run-eta
//                    progress.run-progress button.run-stop button.run-resume img.run-preview .run-error
//   Results          #gallery: .result[data-id][data-status] with button.result-open;
//                    #result-detail[data-id]: #downloads a.download[data-format=F][download] for every
//                    format (class "disabled" for the vector formats of a PNG run); #player (iframe,
//                    left column; data-src = the export/html URL it plays, data-loaded = "1" once shown),
//                    #player-gif (a PNG run's GIF, shown instead of the vector player), #downloads-note

const SVGNS = 'http://www.w3.org/2000/svg';
const CANVAS = 256;
const FORMATS = [
  ['gif', 'GIF'], ['mp4', 'MP4'], ['webp', 'WebP'], ['png', 'PNG frames (.zip)'],
  ['sprite', 'Sprite sheet'], ['svg', 'Animated SVG'], ['svg-frames', 'SVG frames (.zip)'],
  ['lottie', 'Lottie JSON'], ['dotlottie', 'dotLottie'], ['html', 'HTML player'],
];
const ACTIVE = new Set(['queued', 'running', 'stopping']);
// formats made from vector paths: a run of a PNG clipart has none of them
const VECTOR_FORMATS = new Set(['svg', 'svg-frames', 'lottie', 'dotlottie', 'html']);

const $ = (sel, root = document) => root.querySelector(sel);
const $$ = (sel, root = document) => Array.from(root.querySelectorAll(sel));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const clone = (v) => JSON.parse(JSON.stringify(v));
const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const round2 = (v) => Math.round(v * 100) / 100;

const state = {
  mode: 'open',
  status: null,
  projects: [],
  project: null,       // the last Project the server returned
  edit: null,          // {keypoints, bones, names}: the rig as edited (sent with every rig request)
  selected: -1,        // selected keypoint
  selectedBone: -1,
  boneFrom: -1,        // first keypoint of a bone being added
  tool: 'move',
  undo: [],            // stack of {keypoints, bones, names, settings}
  redo: [],
  rigBusy: 0,
  rigChain: Promise.resolve(),
  drag: null,          // {index, offset, start, moved, before}
  pose: null,          // posed keypoints
  poseLayers: null,    // deformed mesh vertices per layer (from the last pose response)
  poseUrl: null,       // picture of the last pose (blob: or data: URL)
  poseInFlight: false,
  posePending: false,
  runs: new Map(),
  previewShown: new Map(), // run id -> step of the preview on screen
  resultId: null,
};

// ---------------------------------------------------------------------------------------------
// server access

async function api(path, { method = 'GET', json, body, headers = {}, raw = false } = {}) {
  const opts = { method, headers: { ...headers } };
  if (json !== undefined) {
    opts.body = JSON.stringify(json);
    opts.headers['Content-Type'] = 'application/json';
  } else if (body !== undefined) {
    opts.body = body;
  }
  let res;
  for (let attempt = 0; ; attempt++) {
    try {
      res = await fetch(path, opts);
      break;
    } catch (e) {
      // connection refused/reset (the server restarting): try again a few times
      if (attempt >= 3) throw new Error(`cannot reach the studio server (${method} ${path}: ${e.message})`);
      await sleep(500 * (attempt + 1));
    }
  }
  if (!res.ok) {
    let msg = `${method} ${path}: HTTP ${res.status}`;
    try {
      const j = await res.json();
      if (j && j.error) msg = j.error;
    } catch { /* not JSON */ }
    const err = new Error(msg);
    err.status = res.status;
    throw err;
  }
  if (raw) return res;
  const type = res.headers.get('Content-Type') || '';
  return type.includes('json') ? res.json() : res.text();
}

function showError(err) {
  const msg = err instanceof Error ? err.message : String(err);
  $('#error-text').textContent = msg;
  $('#error').hidden = false;
  console.warn('studio:', msg);
}
function clearError() {
  $('#error-text').textContent = '';
  $('#error').hidden = true;
}
// wraps an event handler: errors go to the banner
const guard = (fn) => async (...args) => {
  try {
    await fn(...args);
  } catch (e) {
    showError(e);
  }
};

// ---------------------------------------------------------------------------------------------
// modes

const HINTS = {
  open: 'Drop an SVG or PNG, or load the example.',
  'rig:move': 'Drag a keypoint to move it. Click a bone to select it.',
  'rig:add-keypoint': 'Click inside the clipart to add a keypoint.',
  'rig:add-bone': 'Click two keypoints to join them with a bone.',
  pose: 'Drag keypoints to pose the clipart (not saved to the rig).',
  animate: 'The rest pose is animated; progress appears on the right.',
  results: '',
};

function setMode(mode) {
  state.mode = mode;
  document.body.dataset.mode = mode;
  for (const b of $$('button.mode')) b.setAttribute('aria-selected', String(b.dataset.mode === mode));
  for (const p of $$('.panel')) p.hidden = p.dataset.panel !== mode;
  const results = mode === 'results';
  $('#stage').hidden = results;
  $('#player-wrap').hidden = !results;
  $('#messages').hidden = results;
  cancelDrag();
  state.boneFrom = -1;
  if (mode === 'pose' && state.project && (!state.pose || state.pose.length !== state.edit.keypoints.length)) {
    resetPoseState();
  }
  showPicture();
  renderOverlay(true);
  renderHint();
  if (mode === 'animate' || mode === 'results') refreshRuns().catch(showError);
}

function renderHint() {
  const key = state.mode === 'rig' ? `rig:${state.tool}` : state.mode;
  $('#stage-hint').textContent = state.project || state.mode === 'results' ? HINTS[key] || '' : HINTS.open;
}

// ---------------------------------------------------------------------------------------------
// projects

function settingsFromForm() {
  const num = (id) => {
    const v = parseFloat($(id).value);
    return Number.isFinite(v) ? v : undefined;
  };
  const s = { template: $('#template').value };
  const a = num('#max-area'), m = num('#min-angle'), r = num('#rho');
  if (a !== undefined) s.max_area = a;
  if (m !== undefined) s.min_angle = m;
  if (r !== undefined) s.rho = r;
  return s;
}
function settingsToForm(s = {}) {
  if (s.template && ['auto', 'human', 'none'].includes(s.template)) $('#template').value = s.template;
  if (s.max_area !== undefined) $('#max-area').value = s.max_area;
  if (s.min_angle !== undefined) $('#min-angle').value = s.min_angle;
  if (s.rho !== undefined) $('#rho').value = s.rho;
}

function editFromProject(p) {
  const rig = p.rig || {};
  const keypoints = (rig.keypoints || []).map((k) => [k[0], k[1]]);
  const names = keypoints.map((_, i) => (rig.names && rig.names[i]) || '');
  const bones = (rig.bones || []).map((b) => [b[0], b[1]]);
  return { keypoints, bones, names };
}
function snapshot() {
  return { ...clone(state.edit), settings: settingsFromForm() };
}

function setProject(p, { fresh = false } = {}) {
  const prev = state.project;
  state.project = p;
  state.edit = editFromProject(p);
  if (fresh || !prev || prev.id !== p.id) {
    state.undo = [];
    state.redo = [];
    state.selected = -1;
    state.selectedBone = -1;
  }
  if (state.selected >= state.edit.keypoints.length) state.selected = -1;
  if (state.selectedBone >= state.edit.bones.length) state.selectedBone = -1;
  state.boneFrom = -1;
  settingsToForm(p.settings);
  resetPoseState();
  $('#stage').dataset.project = p.id;
  $('#stage-empty').hidden = true;
  $('#project-title').textContent = `${p.name} · ${p.kind.toUpperCase()}`;
  $('#save-rig').href = `/api/projects/${encodeURIComponent(p.id)}/rig.json`;
  $('#save-rig').setAttribute('download', `${p.name.replace(/\.[^.]*$/, '')}.rig.json`);
  if (location.hash !== `#project=${p.id}`) history.replaceState(null, '', `#project=${p.id}`);
  showPicture();
  renderOverlay(true);
  renderMessages();
  renderRigPanel();
  renderProjects();
  renderHint();
}

async function refreshProjects() {
  const r = await api('/api/projects');
  state.projects = r.projects || [];
  renderProjects();
}

function renderProjects() {
  const ul = $('#project-list');
  ul.textContent = '';
  if (!state.projects.length) {
    const li = document.createElement('li');
    li.className = 'hint';
    li.textContent = 'No projects yet.';
    ul.append(li);
    return;
  }
  for (const p of state.projects) {
    const li = document.createElement('li');
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'project';
    b.dataset.id = p.id;
    if (state.project && state.project.id === p.id) b.classList.add('current');
    b.innerHTML = '<span class="name"></span><span class="kind"></span>';
    b.querySelector('.name').textContent = p.name;
    b.querySelector('.kind').textContent = p.kind;
    li.append(b);
    ul.append(li);
  }
}

async function openProject(id) {
  clearError();
  const p = await api(`/api/projects/${encodeURIComponent(id)}`);
  setProject(p, { fresh: true });
}

async function loadExample() {
  clearError();
  const p = await api('/api/projects/example', { method: 'POST' });
  setProject(p, { fresh: true });
  await refreshProjects();
}

async function uploadFile(file) {
  if (!file) return;
  clearError();
  const name = file.name || 'clipart';
  if (!/\.(svg|png)$/i.test(name) && !/^image\/(svg\+xml|png)$/.test(file.type)) {
    throw new Error(`${name}: only SVG and PNG files can be opened`);
  }
  const p = await api(`/api/projects?name=${encodeURIComponent(name)}`, { method: 'POST', body: file });
  setProject(p, { fresh: true });
  await refreshProjects();
}

// ---------------------------------------------------------------------------------------------
// the picture

function rectStyle(img, rect) {
  const [x, y, w, h] = rect || [0, 0, CANVAS, CANVAS];
  img.style.left = `${(x / CANVAS) * 100}%`;
  img.style.top = `${(y / CANVAS) * 100}%`;
  img.style.width = `${(w / CANVAS) * 100}%`;
  img.style.height = `${(h / CANVAS) * 100}%`;
}

function setPicture(src, kind, rect) {
  const img = $('#picture');
  img.dataset.kind = kind;
  rectStyle(img, rect);
  img.hidden = false;
  if (img.getAttribute('src') === src) return Promise.resolve();
  return new Promise((resolve) => {
    const done = () => {
      img.removeEventListener('load', done);
      img.removeEventListener('error', done);
      resolve();
    };
    img.addEventListener('load', done);
    img.addEventListener('error', done);
    img.src = src;
  });
}

// shows the rest picture, or the posed one in pose mode
function showPicture() {
  const p = state.project;
  if (!p) {
    $('#picture').hidden = true;
    return Promise.resolve();
  }
  if (state.mode === 'pose' && state.poseUrl) return setPicture(state.poseUrl, 'pose', state.poseRect);
  const rect = p.kind === 'png' ? p.image_rect : null;
  return setPicture(`/api/projects/${encodeURIComponent(p.id)}/source`, 'source', rect);
}

function renderMessages() {
  const ul = $('#messages');
  ul.textContent = '';
  const rig = (state.project && state.project.rig) || {};
  for (const [cls, list] of [['warning', rig.warnings], ['note', rig.notes]]) {
    for (const m of list || []) {
      const li = document.createElement('li');
      li.className = cls;
      li.textContent = m;
      ul.append(li);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// overlay

function svgEl(tag, attrs) {
  const el = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  return el;
}

function currentKeypoints() {
  if (!state.project) return [];
  return state.mode === 'pose' && state.pose ? state.pose : state.edit.keypoints;
}

// a layer's mesh (the API sends vertices/faces; a rig file's layer nests them in mesh/triangles)
const layerVertices = (l) => l.vertices || (l.mesh && l.mesh.vertices) || [];
const layerFaces = (l) => l.faces || l.triangles || (l.mesh && (l.mesh.faces || l.mesh.triangles)) || [];

function renderMesh() {
  const g = $('#overlay-mesh');
  g.textContent = '';
  if (!state.project || state.mode === 'results') return;
  const layers = (state.project.rig && state.project.rig.layers) || [];
  const parts = [];
  layers.forEach((layer, li) => {
    let verts = layerVertices(layer);
    if (state.mode === 'pose' && state.poseLayers && state.poseLayers[li] && state.poseLayers[li].vertices) {
      verts = state.poseLayers[li].vertices;
    }
    for (const f of layerFaces(layer)) {
      const a = verts[f[0]], b = verts[f[1]], c = verts[f[2]];
      if (!a || !b || !c) continue;
      parts.push(`M${round2(a[0])} ${round2(a[1])}L${round2(b[0])} ${round2(b[1])}L${round2(c[0])} ${round2(c[1])}Z`);
    }
  });
  if (parts.length) g.append(svgEl('path', { class: 'mesh', d: parts.join('') }));
}

function renderSkeleton() {
  const gb = $('#overlay-bones');
  const gk = $('#overlay-keypoints');
  gb.textContent = '';
  gk.textContent = '';
  if (!state.project || state.mode === 'results') return;
  const kps = currentKeypoints();
  const editable = state.mode === 'rig';
  state.edit.bones.forEach(([i, j], b) => {
    const p = kps[i], q = kps[j];
    if (!p || !q) return;
    const cls = ['bone'];
    if (editable && b === state.selectedBone) cls.push('selected');
    gb.append(svgEl('line', { class: cls.join(' '), 'data-index': b, x1: p[0], y1: p[1], x2: q[0], y2: q[1] }));
  });
  // labels point away from the middle of the figure, so left and right neighbours do not collide
  const mid = kps.length ? kps.reduce((s, q) => s + q[0], 0) / kps.length : CANVAS / 2;
  kps.forEach((p, i) => {
    const cls = ['keypoint'];
    if (i === state.selected) cls.push('selected');
    if (i === state.boneFrom) cls.push('bone-from');
    const c = svgEl('circle', { class: cls.join(' '), 'data-index': i, cx: round2(p[0]), cy: round2(p[1]), r: 3.6 });
    const title = svgEl('title', {});
    title.textContent = `${state.edit.names[i] || `keypoint ${i}`} (${p[0].toFixed(1)}, ${p[1].toFixed(1)})`;
    c.append(title);
    gk.append(c);
    const left = p[0] < mid - 1;
    const t = svgEl('text', {
      class: 'label', 'data-index': i, x: round2(p[0] + (left ? -5 : 5)), y: round2(p[1] - 4),
      'text-anchor': left ? 'end' : 'start',
    });
    t.textContent = state.edit.names[i] || String(i);
    gk.append(t);
  });
}

function renderOverlay(withMesh = false) {
  const ov = $('#overlay');
  ov.dataset.mode = state.mode;
  ov.dataset.tool = state.tool;
  if (withMesh) renderMesh();
  renderSkeleton();
}

function toCanvas(e) {
  const m = $('#overlay').getScreenCTM();
  if (!m) return null;
  const pt = new DOMPoint(e.clientX, e.clientY).matrixTransform(m.inverse());
  return [pt.x, pt.y];
}

function onPointerDown(e) {
  if (e.button !== 0 || !state.project) return;
  if (state.mode !== 'rig' && state.mode !== 'pose') return;
  const p = toCanvas(e);
  if (!p) return;
  const kpEl = e.target.closest && e.target.closest('circle.keypoint');
  const boneEl = e.target.closest && e.target.closest('line.bone');
  const kp = kpEl ? Number(kpEl.dataset.index) : -1;
  e.preventDefault();
  if (state.mode === 'rig') {
    if (state.tool === 'add-bone') {
      if (kp >= 0) addBoneClick(kp);
      return;
    }
    if (state.tool === 'add-keypoint' && kp < 0) {
      addKeypoint(p);
      return;
    }
    if (kp < 0) {
      state.selected = -1;
      state.selectedBone = boneEl ? Number(boneEl.dataset.index) : -1;
      renderOverlay();
      renderRigPanel();
      return;
    }
    state.selected = kp;
    state.selectedBone = -1;
    renderRigPanel();
  } else if (kp < 0) {
    return;
  }
  const kps = currentKeypoints();
  state.drag = {
    index: kp,
    pointer: e.pointerId,
    offset: [kps[kp][0] - p[0], kps[kp][1] - p[1]],
    start: [kps[kp][0], kps[kp][1]],
    moved: false,
    before: state.mode === 'rig' ? snapshot() : null,
  };
  try {
    $('#overlay').setPointerCapture(e.pointerId);
  } catch { /* synthetic events */ }
  renderOverlay();
}

function onPointerMove(e) {
  const d = state.drag;
  if (!d || e.pointerId !== d.pointer) return;
  const p = toCanvas(e);
  if (!p) return;
  const x = round2(clamp(p[0] + d.offset[0], 0, CANVAS));
  const y = round2(clamp(p[1] + d.offset[1], 0, CANVAS));
  if (Math.hypot(x - d.start[0], y - d.start[1]) > 0.5) d.moved = true;
  const kps = currentKeypoints();
  kps[d.index] = [x, y];
  renderOverlay(false);
  if (state.mode === 'pose' && d.moved) requestPose();
}

function onPointerUp(e) {
  const d = state.drag;
  if (!d || e.pointerId !== d.pointer) return;
  state.drag = null;
  try {
    $('#overlay').releasePointerCapture(e.pointerId);
  } catch { /* already released */ }
  if (!d.moved) {
    renderOverlay();
    return;
  }
  if (state.mode === 'rig') {
    commitEdit(d.before, state.edit);
    renderRigPanel();
  } else {
    requestPose();
  }
}

function cancelDrag() {
  const d = state.drag;
  if (!d) return;
  state.drag = null;
  const kps = d.before ? state.edit.keypoints : state.pose;
  if (kps && kps[d.index]) kps[d.index] = d.start;
}

// ---------------------------------------------------------------------------------------------
// rig editing

// sends an edit state (keypoints given) or, with auto, the settings only
function postRig(body) {
  const p = state.project;
  if (!p) return Promise.resolve(false);
  const id = p.id;
  state.rigBusy++;
  $('#stage').dataset.rigBusy = String(state.rigBusy);
  const run = async () => {
    try {
      const r = await api(`/api/projects/${encodeURIComponent(id)}/rig`, { method: 'POST', json: body });
      if (state.project && state.project.id === id) setProject(r);
      clearError();
      return true;
    } catch (e) {
      showError(e);
      // the previous rig stays on the server: show it again
      if (state.project && state.project.id === id) {
        state.edit = editFromProject(state.project);
        renderOverlay(true);
        renderRigPanel();
      }
      return false;
    } finally {
      state.rigBusy--;
      $('#stage').dataset.rigBusy = String(state.rigBusy);
    }
  };
  const next = state.rigChain.then(run, run);
  state.rigChain = next.catch(() => false);
  return next;
}

function editBody(edit, settings = settingsFromForm()) {
  return { ...settings, keypoints: edit.keypoints, bones: edit.bones, names: edit.names };
}

// an edit made in the page: remember the state before, send the new one
async function commitEdit(before, edit) {
  state.undo.push(before);
  state.redo = [];
  renderHistory();
  const ok = await postRig(editBody(clone(edit)));
  if (!ok && state.undo[state.undo.length - 1] === before) state.undo.pop();
  renderHistory();
}

async function autoRig() {
  if (!state.project) return;
  const before = snapshot();
  state.undo.push(before);
  state.redo = [];
  renderHistory();
  const ok = await postRig(settingsFromForm());
  if (!ok && state.undo[state.undo.length - 1] === before) state.undo.pop();
  renderHistory();
}

async function rebuild() {
  if (!state.project) return;
  await commitEdit(snapshot(), state.edit);
}

async function restore(target, from, to) {
  // moves one state from stack `from` to the server, the current one onto `to`
  const current = snapshot();
  from.pop();
  to.push(current);
  renderHistory();
  settingsToForm(target.settings);
  const ok = await postRig(editBody(target, target.settings));
  if (!ok) {
    to.pop();
    from.push(target);
    settingsToForm(current.settings);
  }
  renderHistory();
}
function undo() {
  if (state.mode !== 'rig' && state.mode !== 'open') setMode('rig');
  if (state.undo.length && state.project) restore(state.undo[state.undo.length - 1], state.undo, state.redo);
}
function redo() {
  if (state.mode !== 'rig' && state.mode !== 'open') setMode('rig');
  if (state.redo.length && state.project) restore(state.redo[state.redo.length - 1], state.redo, state.undo);
}

function addKeypoint(p) {
  const before = snapshot();
  const e = clone(state.edit);
  e.keypoints.push([round2(clamp(p[0], 0, CANVAS)), round2(clamp(p[1], 0, CANVAS))]);
  e.names.push('');
  // joined to the selected keypoint, when there is one
  if (state.selected >= 0 && state.selected < state.edit.keypoints.length) e.bones.push([state.selected, e.keypoints.length - 1]);
  state.edit = e;
  state.selected = e.keypoints.length - 1;
  state.selectedBone = -1;
  renderOverlay();
  renderRigPanel();
  commitEdit(before, e);
}

function addBoneClick(kp) {
  if (state.boneFrom < 0 || state.boneFrom === kp) {
    state.boneFrom = state.boneFrom === kp ? -1 : kp;
    state.selected = kp;
    renderOverlay();
    renderRigPanel();
    return;
  }
  const a = state.boneFrom, b = kp;
  state.boneFrom = -1;
  state.selected = b;
  if (state.edit.bones.some(([i, j]) => (i === a && j === b) || (i === b && j === a))) {
    renderOverlay();
    showError(`keypoints ${a} and ${b} are already joined`);
    return;
  }
  const before = snapshot();
  const e = clone(state.edit);
  e.bones.push([a, b]);
  state.edit = e;
  state.selectedBone = e.bones.length - 1;
  renderOverlay();
  renderRigPanel();
  commitEdit(before, e);
}

function deleteKeypoint() {
  const k = state.selected;
  if (!state.project || k < 0 || k >= state.edit.keypoints.length) return;
  const before = snapshot();
  const e = clone(state.edit);
  e.keypoints.splice(k, 1);
  e.names.splice(k, 1);
  e.bones = e.bones
    .filter(([i, j]) => i !== k && j !== k)
    .map(([i, j]) => [i > k ? i - 1 : i, j > k ? j - 1 : j]);
  state.edit = e;
  state.selected = -1;
  state.selectedBone = -1;
  renderOverlay();
  renderRigPanel();
  commitEdit(before, e);
}

function deleteBone() {
  const b = state.selectedBone;
  if (!state.project || b < 0 || b >= state.edit.bones.length) return;
  const before = snapshot();
  const e = clone(state.edit);
  e.bones.splice(b, 1);
  state.edit = e;
  state.selectedBone = -1;
  renderOverlay();
  renderRigPanel();
  commitEdit(before, e);
}

function renameKeypoint() {
  const k = state.selected;
  if (!state.project || k < 0) return;
  const name = $('#keypoint-name').value.trim();
  if ((state.edit.names[k] || '') === name) return;
  const before = snapshot();
  const e = clone(state.edit);
  e.names[k] = name;
  state.edit = e;
  renderOverlay();
  commitEdit(before, e);
}

async function loadRigFile(file) {
  if (!file || !state.project) return;
  clearError();
  const text = await file.text();
  const before = snapshot();
  const p = await api(`/api/projects/${encodeURIComponent(state.project.id)}/rig.json`, {
    method: 'PUT', body: text, headers: { 'Content-Type': 'application/json' },
  });
  state.undo.push(before);
  state.redo = [];
  setProject(p);
  renderHistory();
}

function setTool(tool) {
  state.tool = tool;
  state.boneFrom = -1;
  for (const b of $$('#tools button')) b.setAttribute('aria-pressed', String(b.dataset.tool === tool));
  renderOverlay();
  renderHint();
}

function renderHistory() {
  $('#undo').disabled = !state.project || !state.undo.length;
  $('#redo').disabled = !state.project || !state.redo.length;
}

function renderRigPanel() {
  renderHistory();
  const p = state.project;
  const has = !!p;
  for (const id of ['#rebuild', '#auto-rig', '#load-rig', '#template']) $(id).disabled = !has;
  $('#save-rig').classList.toggle('disabled', !has);
  const k = state.selected;
  $('#delete-keypoint').disabled = !has || k < 0;
  $('#delete-bone').disabled = !has || state.selectedBone < 0;
  const nameInput = $('#keypoint-name');
  nameInput.disabled = !has || k < 0;
  if (document.activeElement !== nameInput) nameInput.value = has && k >= 0 ? state.edit.names[k] || '' : '';
  const ol = $('#keypoint-list');
  ol.textContent = '';
  if (!has) {
    $('#rig-summary').textContent = 'Load a clipart first.';
    return;
  }
  const rig = p.rig || {};
  const tris = (rig.layers || []).reduce((n, l) => n + layerFaces(l).length, 0);
  $('#rig-summary').textContent =
    `${state.edit.keypoints.length} keypoints · ${state.edit.bones.length} bones · template ${rig.template || '?'} · ` +
    `${(rig.layers || []).length} layer(s), ${tris} triangles`;
  state.edit.keypoints.forEach((q, i) => {
    const li = document.createElement('li');
    li.dataset.index = i;
    if (i === k) li.className = 'selected';
    li.textContent = `${state.edit.names[i] || '(unnamed)'}  (${q[0].toFixed(1)}, ${q[1].toFixed(1)})`;
    ol.append(li);
  });
}

// ---------------------------------------------------------------------------------------------
// pose

function resetPoseState() {
  state.pose = state.edit ? clone(state.edit.keypoints) : null;
  state.poseLayers = null;
  if (state.poseUrl && state.poseUrl.startsWith('blob:')) URL.revokeObjectURL(state.poseUrl);
  state.poseUrl = null;
  state.poseRect = null;
  state.posePending = false;
}

function requestPose() {
  if (!state.project || !state.pose) return;
  if (state.poseInFlight) {
    state.posePending = true;
    return;
  }
  state.poseInFlight = true;
  $('#stage').dataset.poseBusy = '1';
  const id = state.project.id;
  const body = { keypoints: state.pose.map((q) => [q[0], q[1]]), method: $('#pose-method').value };
  api(`/api/projects/${encodeURIComponent(id)}/pose`, { method: 'POST', json: body })
    .then((r) => (state.project && state.project.id === id ? showPose(r) : null))
    .catch(showError)
    .finally(() => {
      state.poseInFlight = false;
      if (state.posePending) {
        state.posePending = false;
        requestPose();
      } else {
        $('#stage').dataset.poseBusy = '0';
      }
    });
}

async function showPose(r) {
  let url = null;
  if (r.svg) url = URL.createObjectURL(new Blob([r.svg], { type: 'image/svg+xml' }));
  else if (r.png) url = r.png;
  const old = state.poseUrl;
  if (url) {
    state.poseUrl = url;
    state.poseRect = null; // the deformed picture covers the whole canvas
  }
  if (Array.isArray(r.layers)) state.poseLayers = r.layers;
  if (typeof r.ms === 'number') {
    const text = `pose ${r.ms.toFixed(1)} ms`;
    $('#pose-ms').textContent = text;
    $('#pose-ms-panel').textContent = `${r.ms.toFixed(1)} ms`;
  }
  if (state.mode === 'pose') {
    await showPicture();
    if (r.png && state.project.kind === 'png') fitPosePng();
    renderOverlay(true);
  }
  if (old && old !== state.poseUrl && old.startsWith('blob:')) URL.revokeObjectURL(old);
}

// a posed PNG normally covers the canvas; one with the aspect of image_rect (not square) sits there
function fitPosePng() {
  const img = $('#picture');
  const rect = state.project.image_rect;
  if (!rect || !img.naturalWidth || !img.naturalHeight) return;
  const a = img.naturalWidth / img.naturalHeight, b = rect[2] / rect[3];
  if (Math.abs(a - 1) > 0.02 && Math.abs(a - b) < 0.02) {
    state.poseRect = rect;
    rectStyle(img, rect);
  }
}

function resetPose() {
  resetPoseState();
  $('#pose-ms').textContent = '';
  $('#pose-ms-panel').textContent = '–';
  showPicture();
  renderOverlay(true);
}

// ---------------------------------------------------------------------------------------------
// runs

function numField(id) {
  const v = $(id).value.trim();
  if (v === '') return undefined;
  const n = Number(v);
  if (!Number.isFinite(n)) throw new Error(`${id.slice(1)}: not a number`);
  return n;
}

async function startRun(e) {
  e.preventDefault();
  clearError();
  if (!state.project) throw new Error('Load a clipart first (Open).');
  const prompt = $('#prompt').value.trim();
  if (!prompt) throw new Error('Enter a prompt describing the motion, e.g. "a person dancing".');
  const body = { project: state.project.id, prompt };
  for (const [key, id] of [['frames', '#frames'], ['steps', '#steps'], ['seed', '#seed'],
    ['render_size', '#render-size'], ['loop_count', '#loop-count']]) {
    const v = numField(id);
    if (v !== undefined) body[key] = v;
  }
  body.deformation = $('#deformation').value;
  body.trajectory = $('#trajectory').value;
  body.loss = $('#loss').value;
  const run = await api('/api/runs', { method: 'POST', json: body });
  upsertRun(run);
}

async function refreshRuns() {
  const r = await api('/api/runs');
  const seen = new Set();
  // oldest first, so that runs seen for the first time get their order numbers chronologically
  for (const run of [...(r.runs || [])].reverse()) {
    seen.add(run.id);
    noteRun(run);
    state.runs.set(run.id, run);
  }
  for (const id of [...state.runs.keys()]) if (!seen.has(id)) state.runs.delete(id);
  renderRuns();
}

// order of first sight: breaks ties of `created` (whole seconds) between runs
const runOrder = new Map();
function noteRun(run) {
  if (!runOrder.has(run.id)) runOrder.set(run.id, runOrder.size);
}

let renderRunsTimer = 0;
function upsertRun(run) {
  if (!run || !run.id) return;
  noteRun(run);
  state.runs.set(run.id, run);
  if (!renderRunsTimer) {
    renderRunsTimer = requestAnimationFrame(() => {
      renderRunsTimer = 0;
      renderRuns();
    });
  }
}

function sortedRuns() {
  return [...state.runs.values()].sort((a, b) => {
    const ca = a.created || '', cb = b.created || '';
    if (ca !== cb) return ca < cb ? 1 : -1;
    return (runOrder.get(b.id) || 0) - (runOrder.get(a.id) || 0);
  });
}

function fmtEta(s) {
  if (typeof s !== 'number' || !Number.isFinite(s) || s < 0) return '';
  if (s < 60) return `${Math.round(s)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${Math.round(s - m * 60)} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}
function fmtLoss(v) {
  const a = Math.abs(v);
  return a !== 0 && (a >= 1e5 || a < 1e-3) ? v.toExponential(3) : v.toPrecision(5);
}
function projectName(id) {
  const p = state.projects.find((q) => q.id === id);
  return p ? p.name : id;
}

function runRow(run) {
  const row = document.createElement('div');
  row.className = 'run';
  row.dataset.id = run.id;
  row.innerHTML = `
    <img class="run-preview" alt="preview" hidden>
    <div class="run-body">
      <div class="run-head"><span class="run-prompt"></span><span class="run-status badge"></span></div>
      <div class="run-meta"><span class="run-project"></span> · <span class="run-step"></span>
        · loss <span class="run-loss"></span> · ETA <span class="run-eta"></span></div>
      <progress class="run-progress" max="1" value="0"></progress>
      <div class="run-error"></div>
      <div class="run-actions">
        <button type="button" class="run-stop">Stop</button>
        <button type="button" class="run-resume">Resume</button>
      </div>
    </div>`;
  return row;
}

function updateRunRow(row, run) {
  const st = run.status || 'queued';
  row.dataset.status = st;
  $('.run-prompt', row).textContent = run.prompt || '';
  const badge = $('.run-status', row);
  badge.textContent = st;
  badge.dataset.status = st;
  $('.run-project', row).textContent = projectName(run.project);
  const steps = run.steps || 0;
  $('.run-step', row).textContent = `step ${run.step || 0}/${steps}`;
  $('.run-loss', row).textContent = typeof run.loss === 'number' && run.step > 0 ? fmtLoss(run.loss) : '–';
  $('.run-eta', row).textContent = st === 'running' ? fmtEta(run.eta_s) || '…' : '–';
  const prog = $('.run-progress', row);
  prog.max = Math.max(1, steps);
  prog.value = st === 'done' ? prog.max : Math.min(run.step || 0, prog.max);
  $('.run-error', row).textContent = run.error || '';
  $('.run-stop', row).disabled = !(st === 'queued' || st === 'running');
  $('.run-resume', row).disabled = !(st === 'stopped' || st === 'failed');
  updatePreview($('.run-preview', row), run);
}

// the latest preview GIF, reloaded when the step changes (at most about once a second)
const previewTimes = new Map();
function updatePreview(img, run) {
  if (!run.has_preview) return;
  const key = `${run.step || 0}:${run.status}`;
  if (img.dataset.key === key) return;
  const now = Date.now();
  const last = previewTimes.get(img) || 0;
  const terminal = !ACTIVE.has(run.status);
  if (!terminal && now - last < 1000) {
    clearTimeout(img._t);
    img._t = setTimeout(() => updatePreview(img, state.runs.get(run.id) || run), 1000 - (now - last));
    return;
  }
  previewTimes.set(img, now);
  img.dataset.key = key;
  img.hidden = false;
  img.src = `/api/runs/${encodeURIComponent(run.id)}/preview.gif?t=${encodeURIComponent(`${run.step || 0}-${run.status}`)}`;
}

function renderRuns() {
  const runs = sortedRuns();
  // Animate: every run, newest first
  const list = $('#run-list');
  const rows = new Map($$('.run', list).map((r) => [r.dataset.id, r]));
  let prev = null;
  for (const run of runs) {
    let row = rows.get(run.id);
    if (!row) row = runRow(run);
    rows.delete(run.id);
    updateRunRow(row, run);
    const want = prev ? prev.nextSibling : list.firstChild;
    if (want !== row) list.insertBefore(row, want);
    prev = row;
  }
  for (const r of rows.values()) r.remove();
  if (!runs.length) list.innerHTML = '<p class="hint">No runs yet.</p>';
  else for (const p of $$('p.hint', list)) p.remove();

  // the queue, in the order the runs will start
  const queued = runs.filter((r) => r.status === 'queued').reverse();
  const q = $('#queue');
  q.textContent = '';
  for (const r of queued) {
    const li = document.createElement('li');
    li.className = 'queued';
    li.dataset.id = r.id;
    li.textContent = `${r.prompt} — ${projectName(r.project)}`;
    q.append(li);
  }
  const running = runs.filter((r) => r.status === 'running' || r.status === 'stopping').length;
  $('#queue-count').textContent = `${running} running · ${queued.length} queued`;
  if (!queued.length) q.innerHTML = '<li class="hint">Nothing waiting.</li>';

  renderGallery(runs);
  schedulePoll(runs);
}

function canPlay(run) {
  return run.status === 'done' || (run.status === 'stopped' && run.has_anim);
}

function renderGallery(runs) {
  const g = $('#gallery');
  const cards = new Map($$('.result', g).map((c) => [c.dataset.id, c]));
  let prev = null;
  for (const run of runs) {
    let card = cards.get(run.id);
    if (!card) {
      card = document.createElement('div');
      card.className = 'result';
      card.dataset.id = run.id;
      card.innerHTML = `<img class="result-preview" alt="" hidden>
        <div class="result-body"><div class="result-prompt"></div>
        <div class="result-meta"></div>
        <button type="button" class="result-open">Play &amp; export</button></div>`;
    }
    cards.delete(run.id);
    card.dataset.status = run.status;
    card.classList.toggle('current', run.id === state.resultId);
    $('.result-prompt', card).textContent = run.prompt || '';
    $('.result-meta', card).textContent =
      `${run.status} · ${projectName(run.project)} · step ${run.step || 0}/${run.steps || 0}` +
      (run.created ? ` · ${run.created.replace('T', ' ').replace('Z', '')}` : '');
    $('.result-open', card).disabled = !canPlay(run);
    updatePreview($('.result-preview', card), run);
    const want = prev ? prev.nextSibling : g.firstChild;
    if (want !== card) g.insertBefore(card, want);
    prev = card;
  }
  for (const c of cards.values()) c.remove();
  if (!runs.length) g.innerHTML = '<p class="hint">No runs yet: start one in Animate.</p>';
  else for (const p of $$('p.hint', g)) p.remove();
}

async function projectKind(id) {
  let p = state.projects.find((q) => q.id === id);
  if (!p) {
    await refreshProjects().catch(() => {});
    p = state.projects.find((q) => q.id === id);
  }
  return p ? p.kind : 'svg';
}

async function openResult(id) {
  const run = state.runs.get(id);
  if (!run) return;
  state.resultId = id;
  const bitmap = (await projectKind(run.project)) === 'png';
  if (state.resultId !== id) return;
  const detail = $('#result-detail');
  detail.dataset.id = id;
  detail.hidden = false;
  $('#result-title').textContent = `${run.prompt} — ${projectName(run.project)} (${run.id})`;
  const dl = $('#downloads');
  dl.textContent = '';
  const base = `/api/runs/${encodeURIComponent(id)}/export/`;
  for (const [fmt, label] of FORMATS) {
    const a = document.createElement('a');
    a.className = 'download button';
    a.dataset.format = fmt;
    a.href = base + fmt;
    a.setAttribute('download', '');
    a.textContent = label;
    if (bitmap && VECTOR_FORMATS.has(fmt)) {
      a.classList.add('disabled');
      a.setAttribute('aria-disabled', 'true');
      a.title = 'vector formats need an SVG clipart (this run animates a PNG)';
    }
    dl.append(a);
  }
  $('#downloads-note').hidden = !bitmap;
  for (const c of $$('#gallery .result')) c.classList.toggle('current', c.dataset.id === id);
  $('#player-empty').hidden = true;
  const frame = $('#player');
  const gif = $('#player-gif');
  frame.dataset.loaded = '0';
  if (bitmap) {
    // no vector player for a bitmap: the GIF plays instead
    frame.hidden = true;
    frame.removeAttribute('srcdoc');
    gif.hidden = false;
    gif.src = `${base}gif?t=${encodeURIComponent(run.step || 0)}`;
    return;
  }
  gif.hidden = true;
  gif.removeAttribute('src');
  frame.hidden = false;
  // played from its text (srcdoc), which works whether or not the server sends it as an attachment
  frame.dataset.src = `${base}html`;
  const html = await api(`${base}html`);
  if (state.resultId !== id) return;
  frame.onload = () => { frame.dataset.loaded = '1'; };
  frame.srcdoc = html;
}

let pollTimer = 0;
function schedulePoll(runs) {
  // a safety net next to the event stream while something is active
  if (pollTimer || !runs.some((r) => ACTIVE.has(r.status))) return;
  pollTimer = setTimeout(() => {
    pollTimer = 0;
    refreshRuns().catch(() => {});
  }, 5000);
}

function connectEvents() {
  let es;
  try {
    es = new EventSource('/api/events');
  } catch {
    return;
  }
  es.addEventListener('run', (e) => {
    try {
      upsertRun(JSON.parse(e.data));
    } catch { /* a malformed event */ }
  });
  es.onopen = () => refreshRuns().catch(() => {});
  es.onerror = () => {
    if (es.readyState === EventSource.CLOSED) setTimeout(connectEvents, 3000);
  };
}

async function runAction(id, action) {
  clearError();
  const run = await api(`/api/runs/${encodeURIComponent(id)}/${action}`, { method: 'POST' });
  upsertRun(run);
}

// ---------------------------------------------------------------------------------------------
// status

async function loadStatus() {
  const s = await api('/api/status');
  state.status = s;
  $('#version').textContent = s.version ? (/^\d/.test(s.version) ? `v${s.version}` : s.version) : '';
  $('#version').title = s.workspace ? `workspace: ${s.workspace}` : '';
  const ok = !s.model || s.model.ok !== false;
  const notice = $('#model-notice');
  if (!ok) {
    // the first line says what is wrong; the rest (where it looked, how to get the weights) folds away
    const msg = (s.model.message || 'no text-to-video model').trim();
    const [first, ...rest] = msg.split('\n');
    notice.textContent = '';
    const head = document.createElement('div');
    head.textContent = `Animation is unavailable: ${first} Opening, rigging and posing still work.`;
    notice.append(head);
    if (rest.length) {
      const d = document.createElement('details');
      const sum = document.createElement('summary');
      sum.textContent = 'Where it looked and how to get the weights';
      const pre = document.createElement('pre');
      pre.textContent = rest.join('\n');
      d.append(sum, pre);
      notice.append(d);
    }
    notice.hidden = false;
  } else {
    notice.hidden = true;
  }
  $('#start-run').disabled = !ok;
  $('#start-hint').textContent = ok ? '' : 'no model: see the notice above';
}

// ---------------------------------------------------------------------------------------------
// wiring

function isTyping(e) {
  const t = e.target;
  return t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT' || t.isContentEditable);
}

function wire() {
  for (const b of $$('button.mode')) b.addEventListener('click', () => setMode(b.dataset.mode));
  $('#error-close').addEventListener('click', clearError);

  // Open
  $('#load-example').addEventListener('click', guard(loadExample));
  $('#file-input').addEventListener('change', guard(async (e) => {
    const f = e.target.files && e.target.files[0];
    e.target.value = '';
    await uploadFile(f);
  }));
  const dz = $('#drop-zone');
  for (const el of [dz, $('#stage')]) {
    el.addEventListener('dragover', (e) => {
      e.preventDefault();
      dz.classList.add('over');
    });
    el.addEventListener('dragleave', () => dz.classList.remove('over'));
    el.addEventListener('drop', guard(async (e) => {
      e.preventDefault();
      dz.classList.remove('over');
      const f = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
      await uploadFile(f);
    }));
  }
  // a file dropped elsewhere must not replace the page
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => e.preventDefault());
  $('#project-list').addEventListener('click', guard(async (e) => {
    const b = e.target.closest('button.project');
    if (b) await openProject(b.dataset.id);
  }));

  // stage
  const ov = $('#overlay');
  ov.addEventListener('pointerdown', onPointerDown);
  ov.addEventListener('pointermove', onPointerMove);
  ov.addEventListener('pointerup', onPointerUp);
  ov.addEventListener('pointercancel', onPointerUp);

  // Rig
  for (const b of $$('#tools button')) b.addEventListener('click', () => setTool(b.dataset.tool));
  $('#delete-keypoint').addEventListener('click', deleteKeypoint);
  $('#delete-bone').addEventListener('click', deleteBone);
  $('#keypoint-name').addEventListener('change', renameKeypoint);
  $('#template').addEventListener('change', guard(autoRig));
  $('#auto-rig').addEventListener('click', guard(autoRig));
  $('#rebuild').addEventListener('click', guard(rebuild));
  $('#undo').addEventListener('click', undo);
  $('#redo').addEventListener('click', redo);
  $('#save-rig').addEventListener('click', (e) => {
    if (!state.project) e.preventDefault();
  });
  $('#load-rig').addEventListener('click', () => $('#rig-file-input').click());
  $('#rig-file-input').addEventListener('change', guard(async (e) => {
    const f = e.target.files && e.target.files[0];
    e.target.value = '';
    await loadRigFile(f);
  }));
  $('#keypoint-list').addEventListener('click', (e) => {
    const li = e.target.closest('li[data-index]');
    if (!li) return;
    state.selected = Number(li.dataset.index);
    state.selectedBone = -1;
    renderOverlay();
    renderRigPanel();
  });

  // Pose
  $('#pose-reset').addEventListener('click', resetPose);
  $('#pose-method').addEventListener('change', () => {
    if (state.poseUrl) requestPose();
  });

  // Animate
  $('#run-form').addEventListener('submit', guard(startRun));
  $('#run-list').addEventListener('click', guard(async (e) => {
    const row = e.target.closest('.run');
    if (!row) return;
    if (e.target.closest('.run-stop')) await runAction(row.dataset.id, 'stop');
    else if (e.target.closest('.run-resume')) await runAction(row.dataset.id, 'resume');
  }));

  // Results
  $('#downloads').addEventListener('click', (e) => {
    const a = e.target.closest('a.download');
    if (a && a.classList.contains('disabled')) {
      e.preventDefault();
      showError(a.title);
    }
  });
  $('#gallery').addEventListener('click', guard(async (e) => {
    const b = e.target.closest('.result-open');
    if (b) await openResult(b.closest('.result').dataset.id);
  }));

  // keyboard
  document.addEventListener('keydown', (e) => {
    const mod = e.ctrlKey || e.metaKey;
    if (mod && (e.key === 'z' || e.key === 'Z')) {
      if (isTyping(e) && e.target.id !== 'template') return;
      e.preventDefault();
      if (e.shiftKey) redo();
      else undo();
      return;
    }
    if (mod && (e.key === 'y' || e.key === 'Y')) {
      if (isTyping(e)) return;
      e.preventDefault();
      redo();
      return;
    }
    if (isTyping(e) || mod || e.altKey || state.mode !== 'rig') return;
    if (e.key === 'Delete' || e.key === 'Backspace') {
      e.preventDefault();
      if (state.selected >= 0) deleteKeypoint();
      else if (state.selectedBone >= 0) deleteBone();
    } else if (e.key === 'Escape') {
      state.boneFrom = -1;
      state.selected = -1;
      state.selectedBone = -1;
      renderOverlay();
      renderRigPanel();
    } else if (e.key === 'v' || e.key === 'V') setTool('move');
    else if (e.key === 'k' || e.key === 'K') setTool('add-keypoint');
    else if (e.key === 'b' || e.key === 'B') setTool('add-bone');
  });
}

async function init() {
  wire();
  setMode('open');
  renderRigPanel();
  renderProjects();
  renderRuns();
  await Promise.all([loadStatus().catch(showError), refreshProjects().catch(showError)]);
  connectEvents();
  const m = /^#project=([A-Za-z0-9_-]+)$/.exec(location.hash);
  if (m) await openProject(m[1]).catch(showError);
}

init();
