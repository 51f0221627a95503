#!/usr/bin/env node
// End-to-end test of `aniclipart studio` in a real browser (Debian's chromium, headless, driven by
// puppeteer-core): open the example, edit the rig by dragging, pose, animate with the tiny model and
// download the exports through the page's links.
//
//   node studio_browser_test.mjs --cli build/apps/cli/aniclipart --model ../shared/fixtures/tiny-t2v
//        [--workspace DIR] [--screenshots DIR] [--chromium PATH] [--timeout SECONDS]
//
// puppeteer-core comes from third_party/node/node_modules (scripts/setup.sh installs it), or from the
// node_modules folder named by ANICLIPART_NODE_MODULES. Exit status: 0 (prints PASS), 1 (prints the
// failure), 77 (skipped: puppeteer-core or chromium missing).
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..', '..');
const FORMATS = ['gif', 'mp4', 'webp', 'png', 'sprite', 'svg', 'svg-frames', 'lottie', 'dotlottie', 'html'];
const t0 = Date.now();
const elapsed = () => ((Date.now() - t0) / 1000).toFixed(1);
const log = (msg) => console.log(`[${elapsed().padStart(6)} s] ${msg}`);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

class Failure extends Error {}
function check(cond, msg) {
  if (!cond) throw new Failure(msg);
}

// ------------------------------------------------------------------------------------------------
// arguments

function parseArgs(argv) {
  const a = { timeout: 480 };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const v = () => {
      if (i + 1 >= argv.length) usage(`${k} needs a value`);
      return argv[++i];
    };
    if (k === '--cli') a.cli = v();
    else if (k === '--model') a.model = v();
    else if (k === '--workspace') a.workspace = v();
    else if (k === '--screenshots') a.screenshots = v();
    else if (k === '--chromium') a.chromium = v();
    else if (k === '--timeout') a.timeout = Number(v());
    else if (k === '-h' || k === '--help') usage();
    else usage(`unknown argument ${k}`);
  }
  if (!a.cli) usage('--cli PATH is required');
  return a;
}
function usage(msg) {
  if (msg) console.error(`studio_browser_test: ${msg}`);
  console.error('usage: node studio_browser_test.mjs --cli PATH [--model DIR] [--workspace DIR] ' +
    '[--screenshots DIR] [--chromium PATH] [--timeout SECONDS]');
  process.exit(msg ? 1 : 0);
}

function skip(msg) {
  console.log(`SKIP: ${msg}`);
  process.exit(77);
}

// ------------------------------------------------------------------------------------------------
// images: a small PNG decoder (8-bit, non-interlaced) and a GIF block walker

function decodePng(buf) {
  const sig = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  check(buf.length > 8 && buf.subarray(0, 8).equals(sig), 'screenshot is not a PNG');
  let pos = 8, width = 0, height = 0, depth = 0, type = 0, interlace = 0, palette = null;
  const idat = [];
  while (pos + 8 <= buf.length) {
    const len = buf.readUInt32BE(pos);
    const kind = buf.toString('latin1', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    pos += 12 + len;
    if (kind === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      type = data[9];
      interlace = data[12];
    } else if (kind === 'PLTE') palette = data;
    else if (kind === 'IDAT') idat.push(data);
    else if (kind === 'IEND') break;
  }
  check(depth === 8 && interlace === 0, `unsupported PNG (bit depth ${depth}, interlace ${interlace})`);
  const channels = { 0: 1, 2: 3, 3: 1, 4: 2, 6: 4 }[type];
  check(channels, `unsupported PNG colour type ${type}`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  check(raw.length >= height * (stride + 1), 'truncated PNG data');
  const px = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    const src = y * (stride + 1) + 1;
    const dst = y * stride;
    for (let x = 0; x < stride; x++) {
      const cur = raw[src + x];
      const a = x >= channels ? px[dst + x - channels] : 0;
      const b = y > 0 ? px[dst - stride + x] : 0;
      const c = x >= channels && y > 0 ? px[dst - stride + x - channels] : 0;
      let v;
      if (f === 0) v = cur;
      else if (f === 1) v = cur + a;
      else if (f === 2) v = cur + b;
      else if (f === 3) v = cur + ((a + b) >> 1);
      else if (f === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v = cur + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
      } else throw new Failure(`bad PNG filter ${f}`);
      px[dst + x] = v & 255;
    }
  }
  // to RGBA
  const rgba = Buffer.alloc(width * height * 4);
  for (let i = 0; i < width * height; i++) {
    let r, g, b, al = 255;
    const s = i * channels;
    if (type === 0) r = g = b = px[s];
    else if (type === 4) { r = g = b = px[s]; al = px[s + 1]; }
    else if (type === 2) { r = px[s]; g = px[s + 1]; b = px[s + 2]; }
    else if (type === 6) { r = px[s]; g = px[s + 1]; b = px[s + 2]; al = px[s + 3]; }
    else { const k = px[s] * 3; r = palette[k]; g = palette[k + 1]; b = palette[k + 2]; }
    rgba[i * 4] = r; rgba[i * 4 + 1] = g; rgba[i * 4 + 2] = b; rgba[i * 4 + 3] = al;
  }
  return { width, height, rgba };
}

function differingPixels(pngA, pngB, tolerance = 8) {
  const a = decodePng(pngA), b = decodePng(pngB);
  check(a.width === b.width && a.height === b.height,
    `screenshots differ in size (${a.width}x${a.height} vs ${b.width}x${b.height})`);
  let n = 0;
  for (let i = 0; i < a.width * a.height; i++) {
    for (let c = 0; c < 4; c++) {
      if (Math.abs(a.rgba[i * 4 + c] - b.rgba[i * 4 + c]) > tolerance) {
        n++;
        break;
      }
    }
  }
  return { n, total: a.width * a.height };
}

function inspectGif(buf) {
  check(buf.length >= 14, `GIF too short (${buf.length} bytes)`);
  const sig = buf.toString('latin1', 0, 6);
  check(sig === 'GIF89a' || sig === 'GIF87a', `not a GIF (starts with ${JSON.stringify(sig)})`);
  const width = buf.readUInt16LE(6), height = buf.readUInt16LE(8);
  const flags = buf[10];
  let pos = 13;
  if (flags & 0x80) pos += 3 * (1 << ((flags & 7) + 1));
  const subBlocks = () => {
    for (;;) {
      check(pos < buf.length, 'GIF truncated inside a data block');
      const n = buf[pos++];
      if (n === 0) return;
      pos += n;
    }
  };
  let images = 0, trailer = false;
  while (pos < buf.length) {
    const b = buf[pos++];
    if (b === 0x3b) {
      trailer = true;
      break;
    } else if (b === 0x21) {
      pos++; // label
      subBlocks();
    } else if (b === 0x2c) {
      images++;
      check(pos + 9 <= buf.length, 'GIF truncated in an image descriptor');
      const f = buf[pos + 8];
      pos += 9;
      if (f & 0x80) pos += 3 * (1 << ((f & 7) + 1));
      pos++; // LZW minimum code size
      subBlocks();
    } else {
      throw new Failure(`GIF: unexpected block 0x${b.toString(16)} at byte ${pos - 1}`);
    }
  }
  return { sig, width, height, images, trailer };
}

// ------------------------------------------------------------------------------------------------
// the server

function startServer(args, workspace) {
  const argv = ['studio', '--port', '0', '--workspace', workspace];
  if (args.model) argv.push('--model', args.model);
  log(`starting ${args.cli} ${argv.join(' ')}`);
  const proc = spawn(args.cli, argv, { stdio: ['ignore', 'pipe', 'pipe'] });
  const out = { stderr: '', stdout: '' };
  proc.stderr.on('data', (d) => {
    out.stderr = (out.stderr + d.toString()).slice(-20000);
  });
  const ready = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Failure('the server printed no "studio: listening on" line within 60 s')), 60000);
    proc.stdout.on('data', (d) => {
      out.stdout = (out.stdout + d.toString()).slice(-20000);
      const m = /studio: listening on (http:\/\/127\.0\.0\.1:(\d+)\/)/.exec(out.stdout);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    proc.on('error', (e) => {
      clearTimeout(timer);
      reject(new Failure(`cannot start ${args.cli}: ${e.message}`));
    });
    proc.on('exit', (code, sig) => {
      clearTimeout(timer);
      reject(new Failure(`the server exited (${sig || code}) before listening`));
    });
  });
  return { proc, out, ready };
}

async function stopServer(server) {
  if (!server || server.proc.exitCode !== null || server.proc.signalCode !== null) return;
  const exited = new Promise((r) => server.proc.once('exit', r));
  server.proc.kill('SIGTERM');
  const t = await Promise.race([exited.then(() => 'exited'), sleep(5000).then(() => 'timeout')]);
  if (t === 'timeout') {
    log('the server did not stop on SIGTERM within 5 s: killing it');
    server.proc.kill('SIGKILL');
    await Promise.race([exited, sleep(2000)]);
  }
}

// ------------------------------------------------------------------------------------------------
// page helpers

// fetch from the page (same origin), retrying on connection errors (the server may be restarting)
async function pageFetch(page, url, { as = 'json', method = 'GET' } = {}) {
  return page.evaluate(async (url, as, method) => {
    let res, lastErr;
    for (let i = 0; i < 5; i++) {
      try {
        res = await fetch(url, { method });
        break;
      } catch (e) {
        lastErr = e;
        await new Promise((r) => setTimeout(r, 500 * (i + 1)));
      }
    }
    if (!res) return { status: 0, error: String(lastErr) };
    const out = { status: res.status, type: res.headers.get('Content-Type') || '',
      disposition: res.headers.get('Content-Disposition') || '' };
    if (as === 'bytes') {
      const bytes = new Uint8Array(await res.arrayBuffer());
      let s = '';
      for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
      out.base64 = btoa(s);
    } else {
      out.text = await res.text();
    }
    return out;
  }, url, as, method);
}
async function getJson(page, url) {
  const r = await pageFetch(page, url);
  check(r.status === 200, `GET ${url}: ${r.status} ${r.error || r.text}`);
  return JSON.parse(r.text);
}

async function errorBanner(page) {
  return page.$eval('#error', (el) => (el.hidden ? '' : (el.querySelector('#error-text').textContent || '').trim()));
}
async function expectNoError(page, when) {
  const e = await errorBanner(page);
  check(!e, `${when}: the page shows the error "${e}"`);
}

async function center(page, selector) {
  return page.$eval(selector, (el) => {
    const r = el.getBoundingClientRect();
    return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
  });
}

// true when a click at the element's centre reaches the element itself
async function hittable(page, selector) {
  return page.$eval(selector, (el) => {
    const r = el.getBoundingClientRect();
    const hit = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
    return hit === el;
  });
}

async function drag(page, from, dx, dy, steps = 12) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(from.x + (dx * i) / steps, from.y + (dy * i) / steps);
    await sleep(15);
  }
  await page.mouse.up();
}

// the stage without the overlay: what the picture alone looks like
async function stagePicture(page) {
  await page.$eval('#overlay', (el) => { el.style.visibility = 'hidden'; });
  const clip = await page.$eval('#stage', (el) => {
    const r = el.getBoundingClientRect();
    return { x: Math.round(r.x) + 1, y: Math.round(r.y) + 1, width: Math.round(r.width) - 2, height: Math.round(r.height) - 2 };
  });
  await sleep(50);
  const png = await page.screenshot({ clip, type: 'png' });
  await page.$eval('#overlay', (el) => { el.style.visibility = ''; });
  return Buffer.from(png);
}

function waitForApi(page, pathEnd, method, timeout = 30000) {
  return page.waitForResponse((r) => {
    const u = new URL(r.url());
    return u.pathname === pathEnd && r.request().method() === method;
  }, { timeout });
}

// ------------------------------------------------------------------------------------------------
// the test

async function run(args, ctx) {
  const shot = async (name) => {
    if (!args.screenshots) return;
    await sleep(150);
    await ctx.page.screenshot({ path: path.join(args.screenshots, name), type: 'png' });
    log(`screenshot ${name}`);
  };

  ctx.server = startServer(args, ctx.workspace);
  const base = await ctx.server.ready;
  log(`server at ${base}`);

  ctx.browser = await ctx.puppeteer.launch({
    executablePath: ctx.chromium,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--window-size=1280,800',
      '--no-first-run', '--no-default-browser-check'],
    defaultViewport: { width: 1280, height: 800 },
  });
  const page = await ctx.browser.newPage();
  ctx.page = page;
  page.setDefaultTimeout(30000);
  page.on('pageerror', (e) => ctx.pageErrors.push(e.message || String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warn') ctx.console.push(`${m.type()}: ${m.text()}`);
  });

  // ---- Open
  await page.goto(base, { waitUntil: 'load' });
  await page.waitForSelector('#load-example');
  log('page loaded');

  // a bad file shows the server's error in the banner
  const bad = path.join(ctx.tmp, 'not-a-clipart.svg');
  fs.writeFileSync(bad, 'this is not an svg file');
  const badResp = waitForApi(page, '/api/projects', 'POST');
  const input = await page.$('#file-input');
  await input.uploadFile(bad);
  const br = await badResp;
  check(br.status() >= 400, `uploading a broken SVG answered ${br.status()}, expected an error`);
  await page.waitForFunction(() => !document.querySelector('#error').hidden &&
    document.querySelector('#error-text').textContent.trim().length > 0, { timeout: 10000 });
  log(`a broken upload shows the error: "${(await errorBanner(page)).slice(0, 100)}"`);
  await page.click('#error-close');

  const exResp = waitForApi(page, '/api/projects/example', 'POST');
  await page.click('#load-example');
  const er = await exResp;
  check(er.status() === 201, `POST /api/projects/example answered ${er.status()}: ${await er.text()}`);
  await page.waitForSelector('#overlay circle.keypoint[data-index="0"]');
  await page.waitForFunction(() => {
    const img = document.querySelector('#picture');
    return !img.hidden && img.complete && img.naturalWidth > 0;
  }, { timeout: 10000 });
  const projectId = await page.$eval('#stage', (el) => el.dataset.project);
  check(projectId, '#stage has no data-project after loading the example');
  const project = await getJson(page, `/api/projects/${projectId}`);
  const K = project.rig.keypoints.length;
  const nCircles = await page.$$eval('#overlay circle.keypoint', (c) => c.length);
  check(nCircles === K, `overlay shows ${nCircles} keypoints, the project has ${K}`);
  const nBones = await page.$$eval('#overlay line.bone', (l) => l.length);
  check(nBones === project.rig.bones.length, `overlay shows ${nBones} bones, the project has ${project.rig.bones.length}`);
  check(await page.$('#overlay path.mesh'), 'overlay draws no mesh');
  const listed = await page.$$eval('#project-list button.project', (b) => b.map((x) => x.dataset.id));
  check(listed.includes(projectId), 'the new project is not in the project list');
  await expectNoError(page, 'after Load example');
  log(`example loaded: project ${projectId}, ${K} keypoints, ${nBones} bones`);
  await shot('open.png');

  const stageWidth = await page.$eval('#stage', (el) => el.getBoundingClientRect().width);
  const pxToCanvas = 256 / stageWidth;
  const names = project.rig.names || [];
  const kps0 = project.rig.keypoints;
  const centroid = kps0.reduce((s, p) => [s[0] + p[0] / K, s[1] + p[1] / K], [0, 0]);

  // ---- Rig: drag a keypoint by about 20 px (towards the middle of the figure, to stay inside it)
  await page.click('#mode-rig');
  await page.waitForSelector('.panel[data-panel="rig"]:not([hidden])');
  const order = [...Array(K).keys()].sort((a, b) => {
    const pa = names[a] === 'head' ? -1 : 0, pb = names[b] === 'head' ? -1 : 0;
    return pa - pb || a - b;
  });
  let rigDone = false;
  for (const i of order.slice(0, 4)) {
    const sel = `#overlay circle.keypoint[data-index="${i}"]`;
    if (!(await hittable(page, sel))) continue;
    const before = (await getJson(page, `/api/projects/${projectId}`)).rig.keypoints[i];
    const cx0 = await page.$eval(sel, (c) => [Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))]);
    let dir = [centroid[0] - before[0], centroid[1] - before[1]];
    const len = Math.hypot(dir[0], dir[1]);
    dir = len > 1 ? [dir[0] / len, dir[1] / len] : [1, 0];
    const d = [20 * dir[0], 20 * dir[1]];
    const resp = waitForApi(page, `/api/projects/${projectId}/rig`, 'POST');
    await drag(page, await center(page, sel), d[0], d[1]);
    const r = await resp;
    await page.waitForFunction(() => document.querySelector('#stage').dataset.rigBusy === '0');
    if (r.status() !== 200) {
      log(`rig edit of keypoint ${i} refused (${r.status()}: ${await r.text()}); trying another`);
      await page.click('#error-close').catch(() => {});
      continue;
    }
    const after = (await getJson(page, `/api/projects/${projectId}`)).rig.keypoints[i];
    const moved = Math.hypot(after[0] - before[0], after[1] - before[1]);
    const expected = 20 * pxToCanvas;
    check(Math.abs(moved - expected) < 2.5,
      `rig: keypoint ${i} moved ${moved.toFixed(2)} canvas px on the server, expected about ${expected.toFixed(2)}`);
    const cx1 = await page.$eval(sel, (c) => [Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))]);
    check(Math.hypot(cx1[0] - cx0[0], cx1[1] - cx0[1]) > 3, 'rig: the overlay circle did not move');
    check(Math.hypot(cx1[0] - after[0], cx1[1] - after[1]) < 0.5,
      `rig: the overlay circle (${cx1}) is not where the server has the keypoint (${after})`);
    const tpl = (await getJson(page, `/api/projects/${projectId}`)).rig.template;
    log(`rig: keypoint ${i} (${names[i] || 'unnamed'}) moved ${moved.toFixed(2)} canvas px; template now "${tpl}"`);
    rigDone = true;
    break;
  }
  check(rigDone, 'rig: no keypoint could be dragged');
  await expectNoError(page, 'after the rig edit');
  check(!(await page.$eval('#undo', (b) => b.disabled)), 'rig: Undo is not enabled after an edit');
  await shot('rig.png');

  // ---- Pose: drag a limb end and require a visibly different picture
  await page.click('#mode-pose');
  await page.waitForSelector('.panel[data-panel="pose"]:not([hidden])');
  const rigNow = (await getJson(page, `/api/projects/${projectId}`)).rig;
  const kps = rigNow.keypoints;
  const wrists = [...Array(kps.length).keys()].filter((i) => /wrist|hand/.test((rigNow.names || [])[i] || ''));
  const far = [...Array(kps.length).keys()].sort((a, b) =>
    Math.hypot(kps[b][0] - centroid[0], kps[b][1] - centroid[1]) - Math.hypot(kps[a][0] - centroid[0], kps[a][1] - centroid[1]));
  const candidates = [...wrists, ...far.filter((i) => !wrists.includes(i))];
  let pi = -1;
  for (const i of candidates) {
    if (await hittable(page, `#overlay circle.keypoint[data-index="${i}"]`)) { pi = i; break; }
  }
  check(pi >= 0, 'pose: no keypoint can be grabbed');
  const restPicture = await stagePicture(page);
  let out = [kps[pi][0] - centroid[0], kps[pi][1] - centroid[1]];
  const ol = Math.hypot(out[0], out[1]) || 1;
  out = [out[0] / ol, out[1] / ol];
  // sideways to the limb: a bend is a visible change whatever the method
  const pd = [-out[1] * 60, out[0] * 60];
  const poseResp = waitForApi(page, `/api/projects/${projectId}/pose`, 'POST');
  await drag(page, await center(page, `#overlay circle.keypoint[data-index="${pi}"]`), pd[0], pd[1], 15);
  const pr = await poseResp;
  check(pr.status() === 200, `pose: POST /pose answered ${pr.status()}: ${await pr.text().catch(() => '')}`);
  await page.waitForFunction(() => {
    const img = document.querySelector('#picture');
    return document.querySelector('#stage').dataset.poseBusy === '0' && img.dataset.kind === 'pose' &&
      img.complete && img.naturalWidth > 0;
  }, { timeout: 20000 });
  await sleep(100);
  const posedPicture = await stagePicture(page);
  const diff = differingPixels(restPicture, posedPicture);
  check(diff.n > 100, `pose: the picture barely changed (${diff.n} of ${diff.total} pixels differ)`);
  const ms = await page.$eval('#pose-ms', (el) => el.textContent.trim());
  check(/\d+(\.\d+)?\s*ms/.test(ms), `pose: no server time shown (#pose-ms is "${ms}")`);
  await expectNoError(page, 'after posing');
  log(`pose: keypoint ${pi} (${(rigNow.names || [])[pi] || 'unnamed'}) dragged; ${diff.n} of ${diff.total} pixels changed; ${ms}`);
  await shot('pose.png');
  await page.click('#pose-reset');
  await page.waitForFunction(() => document.querySelector('#picture').dataset.kind === 'source');
  // leave the pose as it was for the screenshots of the other screens

  // ---- Animate
  await page.click('#mode-animate');
  await page.waitForSelector('.panel[data-panel="animate"]:not([hidden])');
  const notice = await page.$eval('#model-notice', (el) => (el.hidden ? '' : el.textContent.trim()));
  check(!notice, `animate: the page says the model is unavailable: ${notice}`);
  await page.click('#prompt');
  await page.type('#prompt', 'a person dancing');
  await page.evaluate(() => {
    const set = (id, v) => {
      const el = document.getElementById(id);
      el.value = v;
      el.dispatchEvent(new Event('input', { bubbles: true }));
      el.dispatchEvent(new Event('change', { bubbles: true }));
    };
    document.getElementById('advanced').open = true;
    set('frames', '4');
    set('steps', '2');
    set('render-size', '64');
  });
  const runResp = waitForApi(page, '/api/runs', 'POST');
  await page.click('#start-run');
  const rr = await runResp;
  const rrText = await rr.text();
  check(rr.status() === 202 || rr.status() === 200 || rr.status() === 201, `POST /api/runs answered ${rr.status()}: ${rrText}`);
  const runId = JSON.parse(rrText).id;
  check(runId, `POST /api/runs returned no id: ${rrText}`);
  log(`run ${runId} started`);
  await page.waitForSelector(`.run[data-id="${runId}"]`, { timeout: 10000 });
  const seen = new Set();
  const deadline = Date.now() + 240000;
  let status = '';
  for (;;) {
    status = await page.$eval(`.run[data-id="${runId}"]`, (el) => el.dataset.status || '');
    if (!seen.has(status)) {
      seen.add(status);
      log(`run ${runId}: ${status}`);
    }
    if (['done', 'failed', 'stopped'].includes(status)) break;
    check(Date.now() < deadline, `animate: run ${runId} is still "${status}" after 240 s`);
    await sleep(500);
  }
  if (status !== 'done') {
    const e = await page.$eval(`.run[data-id="${runId}"] .run-error`, (el) => el.textContent);
    throw new Failure(`animate: run ${runId} ended "${status}": ${e}`);
  }
  const prog = await page.$eval(`.run[data-id="${runId}"] progress.run-progress`, (p) => [p.value, p.max]);
  check(prog[0] === prog[1], `animate: the progress bar of the done run shows ${prog[0]}/${prog[1]}`);
  await page.waitForFunction((id) => {
    const img = document.querySelector(`.run[data-id="${id}"] img.run-preview`);
    return img && !img.hidden && img.complete && img.naturalWidth > 0;
  }, { timeout: 15000 }, runId).catch(() => { throw new Failure('animate: the done run shows no preview GIF'); });
  await expectNoError(page, 'after the run');
  await shot('animate.png');

  // ---- Results
  await page.click('#mode-results');
  await page.waitForSelector(`.result[data-id="${runId}"] .result-open:not([disabled])`);
  await page.click(`.result[data-id="${runId}"] .result-open`);
  const dsel = `#result-detail[data-id="${runId}"]`;
  await page.waitForSelector(`${dsel} a.download[data-format="gif"]`);
  const links = await page.$$eval(`${dsel} a.download`, (as) => as.map((a) => ({
    format: a.dataset.format, href: a.href, download: a.hasAttribute('download') })));
  for (const f of FORMATS) {
    const l = links.find((x) => x.format === f);
    check(l, `results: no download link for ${f}`);
    check(l.download, `results: the ${f} link has no download attribute`);
    check(new URL(l.href).pathname === `/api/runs/${runId}/export/${f}`, `results: the ${f} link points to ${l.href}`);
  }
  const gifLink = links.find((x) => x.format === 'gif').href;
  const gr = await pageFetch(page, gifLink, { as: 'bytes' });
  check(gr.status === 200, `GET ${gifLink}: ${gr.status} ${gr.error || ''}`);
  const gif = inspectGif(Buffer.from(gr.base64, 'base64'));
  check(gif.width >= 16 && gif.width <= 4096 && gif.height >= 16 && gif.height <= 4096,
    `GIF: implausible logical screen ${gif.width}x${gif.height}`);
  check(gif.images >= 2, `GIF: only ${gif.images} image(s)`);
  log(`gif: ${gif.sig} ${gif.width}x${gif.height}, ${gif.images} frames, ${Buffer.from(gr.base64, 'base64').length} bytes`);
  const lottieLink = links.find((x) => x.format === 'lottie').href;
  const lr = await pageFetch(page, lottieLink);
  check(lr.status === 200, `GET ${lottieLink}: ${lr.status} ${lr.error || ''}`);
  let lottie;
  try {
    lottie = JSON.parse(lr.text);
  } catch (e) {
    throw new Failure(`lottie: not JSON (${e.message}): ${lr.text.slice(0, 200)}`);
  }
  check(Array.isArray(lottie.layers) && lottie.layers.length > 0, 'lottie: no layers');
  check(typeof lottie.fr === 'number' && lottie.fr > 0, `lottie: bad frame rate ${lottie.fr}`);
  log(`lottie: ${lottie.layers.length} layers at ${lottie.fr} fps`);
  await page.waitForSelector('#player[data-loaded="1"]', { timeout: 20000 })
    .catch(() => { throw new Failure('results: the player iframe did not load'); });
  const srcdoc = await page.$eval('#player', (f) => (f.srcdoc || '').length);
  check(srcdoc > 100, 'results: the player iframe is empty');
  await expectNoError(page, 'on the results screen');
  await sleep(600);
  await shot('results.png');

  check(!ctx.pageErrors.length, `uncaught errors in the page:\n  ${ctx.pageErrors.join('\n  ')}`);
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const nodeModules = process.env.ANICLIPART_NODE_MODULES || path.join(repo, 'third_party', 'node', 'node_modules');
  let puppeteer;
  try {
    puppeteer = createRequire(path.join(path.resolve(nodeModules), 'noop.js'))('puppeteer-core');
  } catch (e) {
    skip(`puppeteer-core not found under ${nodeModules} (scripts/setup.sh installs it): ${e.message.split('\n')[0]}`);
  }
  const chromium = args.chromium || process.env.CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(chromium)) skip(`no chromium at ${chromium} (apt-get install chromium)`);
  if (!fs.existsSync(args.cli)) {
    console.log(`FAIL: no executable at ${args.cli}`);
    process.exit(1);
  }
  args.cli = path.resolve(args.cli);
  if (args.model) args.model = path.resolve(args.model);

  const ctx = { puppeteer, chromium, pageErrors: [], console: [], server: null, browser: null, page: null };
  ctx.tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'studio-browser-'));
  ctx.workspace = args.workspace ? path.resolve(args.workspace) : path.join(ctx.tmp, 'workspace');
  fs.mkdirSync(ctx.workspace, { recursive: true });
  if (args.screenshots) fs.mkdirSync(args.screenshots, { recursive: true });

  let code = 0;
  const cleanup = async () => {
    if (ctx.browser) {
      const proc = ctx.browser.process();
      await Promise.race([ctx.browser.close().catch(() => {}), sleep(5000)]);
      if (proc && proc.exitCode === null && proc.signalCode === null) proc.kill('SIGKILL');
      ctx.browser = null;
    }
    await stopServer(ctx.server);
    fs.rmSync(ctx.tmp, { recursive: true, force: true });
  };
  for (const sig of ['SIGINT', 'SIGTERM']) {
    process.on(sig, async () => {
      console.log(`FAIL: interrupted (${sig})`);
      await cleanup();
      process.exit(1);
    });
  }
  const watchdog = new Promise((_, reject) => {
    const t = setTimeout(() => reject(new Failure(`the test took longer than ${args.timeout} s`)), args.timeout * 1000);
    t.unref();
  });
  try {
    await Promise.race([run(args, ctx), watchdog]);
    console.log(`studio browser test: every check passed in ${elapsed()} s`);
    console.log('PASS');
  } catch (e) {
    code = 1;
    if (ctx.page) {
      const failShot = path.join(os.tmpdir(), `studio_browser_failure_${process.pid}.png`);
      if (await ctx.page.screenshot({ path: failShot }).then(() => true, () => false)) {
        console.log(`screenshot of the failure: ${failShot}`);
      }
    }
    const msg = e instanceof Failure ? e.message : (e && e.stack) || String(e);
    if (ctx.console.length) console.log(`page console:\n  ${ctx.console.slice(-20).join('\n  ')}`);
    if (ctx.server && ctx.server.out.stderr) console.log(`server stderr (last lines):\n${ctx.server.out.stderr.split('\n').slice(-30).join('\n')}`);
    console.log(`FAIL: ${msg}`);
  } finally {
    await cleanup();
  }
  process.exit(code);
}

main();
