// Shared by the browser test and the first-LOD measurement: an archive made with the pmc
// binary, `pmc serve` on a free loopback port, and Debian's chromium driven headless by
// playwright-core (no browser download: executablePath is the system's chromium).
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const CHROMIUM = process.env.PMC_CHROMIUM || '/usr/bin/chromium';

// The flags that work on these machines: no sandbox as root, no GPU, no network but loopback.
const CHROMIUM_FLAGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

export function makeTempDir(prefix) {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}

// `pmc add` of every file in `meshDir` into a new catalog and store under `dir`.
export function makeArchive(pmc, meshDir, dir) {
  const db = path.join(dir, 'catalog.sqlite');
  const store = path.join(dir, 'streams');
  const files = fs.readdirSync(meshDir).map((name) => path.join(meshDir, name));
  execFileSync(pmc, ['add', ...files, '--db', db, '--store', store, '--no-draco-baseline'],
               { stdio: ['ignore', 'ignore', 'inherit'] });
  return { db, store };
}

// Starts `pmc serve` on a free port; resolves once it logs where it listens.
export function startServer(pmc, { db, store }, extraArgs = []) {
  const child = spawn(pmc, ['serve', '--db', db, '--store', store, '--listen', '127.0.0.1:0',
                            ...extraArgs], { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  const listening = new Promise((resolve, reject) => {
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const match = /listening on (http:\/\/127\.0\.0\.1:\d+\/)/.exec(log);
      if (match) resolve(match[1]);
    });
    exited.then(({ code }) => reject(new Error(`pmc serve exited (${code}) before listening:\n${log}`)));
    setTimeout(() => reject(new Error(`pmc serve did not listen within 30 s:\n${log}`)), 30000).unref();
  });
  return { child, listening, exited, log: () => log };
}

export async function launchBrowser() {
  const profile = makeTempDir('pmc-chromium-');
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: CHROMIUM_FLAGS,
    viewport: { width: 1100, height: 700 },
  });
  return { context, close: async () => { await context.close(); fs.rmSync(profile, { recursive: true, force: true }); } };
}

// Opens the viewer with URL parameters and waits until it has shown its last LOD (or failed).
export async function openViewer(context, base, params, timeoutMs = 120000) {
  const page = await context.newPage();
  const ranges = [];
  page.on('request', (request) => {
    const range = request.headers().range;
    if (range) ranges.push(range);
  });
  await page.goto(`${base}?${new URLSearchParams(params)}`);
  await page.waitForFunction(() => ['done', 'error'].includes(window.pmcViewer?.phase),
                             null, { timeout: timeoutMs });
  const state = await page.evaluate(() => ({ ...window.pmcViewer, model: undefined }));
  return { page, state, ranges };
}

// The numbers the page shows, as text.
export async function shownStats(page) {
  const text = async (id) => (await page.textContent(`#${id}`)).trim();
  return {
    lod: await text('stat-lod'), vertices: await text('stat-vertices'),
    faces: await text('stat-faces'), error: await text('stat-error'),
  };
}

// Counts the pixels of a screenshot of the canvas that are not the white background, decoding
// the PNG in the page (createImageBitmap) so the check reads what the browser composited.
export async function paintedPixels(page, savePath) {
  const png = await page.locator('#canvas').screenshot();
  if (savePath) fs.writeFileSync(savePath, png);
  return page.evaluate(async (base64) => {
    const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d');
    context.drawImage(bitmap, 0, 0);
    const { data } = context.getImageData(0, 0, bitmap.width, bitmap.height);
    let painted = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] < 200 || data[i + 1] < 200 || data[i + 2] < 200) ++painted;
    }
    return { painted, total: bitmap.width * bitmap.height };
  }, png.toString('base64'));
}

export async function fetchJson(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response.json();
}
