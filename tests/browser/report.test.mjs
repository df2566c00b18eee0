// Opens `egregium analyze -o DIR`'s report.html in headless Chromium, as a person would, and
// checks the WebGL viewer: no console error, a canvas with the mesh drawn on it, and pixels
// that change when the scalar field is switched, the view dragged and the wheel turned.
//
// Needs Debian's chromium (CHROMIUM, default /usr/bin/chromium) and the egregium binary
// (EGREGIUM, default target/release/egregium). Writes docs-style screenshots when
// SCREENSHOT_DIR is set. Exits non-zero on the first failed check.
import { execFileSync } from "node:child_process";
import { mkdtempSync, rmSync, existsSync, readFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "../..");
const egregium = process.env.EGREGIUM || join(root, "target/release/egregium");
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const work = mkdtempSync(join(tmpdir(), "egregium-browser-"));

function check(ok, what) {
  if (!ok) throw new Error(`check failed: ${what}`);
  console.log(`ok: ${what}`);
}

/// Runs analyze on `mesh` (null: the embedded default) into a fresh folder.
function makeReport(name, mesh) {
  const out = join(work, name);
  const args = ["analyze", ...(mesh ? [mesh] : []), "-o", out];
  execFileSync(egregium, args, { stdio: ["ignore", "ignore", "inherit"] });
  return join(out, "report.html");
}

/// The viewer canvas's pixels, summarised in the page: how many differ from the white
/// background, and how many differ from the last snapshot taken.
async function snapshot(page) {
  return page.evaluate(() => {
    const c = document.getElementById("view");
    const ctx = Object.assign(document.createElement("canvas"), {
      width: c.width,
      height: c.height,
    }).getContext("2d");
    ctx.drawImage(c, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let drawn = 0;
    let changed = 0;
    const last = window.__lastPixels;
    for (let i = 0; i < px.length; i += 4) {
      if (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250) drawn++;
      if (last && (px[i] !== last[i] || px[i + 1] !== last[i + 1] || px[i + 2] !== last[i + 2])) changed++;
    }
    window.__lastPixels = px;
    return { drawn, changed, total: px.length / 4 };
  });
}

async function checkReport(browser, html, label, fields) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const problems = [];
  page.on("console", (m) => {
    // The GPU process's performance notes come from this test's own pixel reads (drawImage
    // of the WebGL canvas stalls the pipeline); any other warning, and every error, fails.
    const perfNote = m.text().includes("GL Driver Message (OpenGL, Performance");
    if (m.type() === "error" || (m.type() === "warning" && !perfNote)) {
      problems.push(`${m.type()}: ${m.text()}`);
    }
  });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("request", (r) => {
    if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) problems.push(`request: ${r.url()}`);
  });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.egregiumViewer && window.egregiumViewer.ready, null, {
    timeout: 30000,
  });
  const renderer = await page.evaluate(() => {
    const gl = document.createElement("canvas").getContext("webgl");
    const ext = gl && gl.getExtension("WEBGL_debug_renderer_info");
    return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : String(gl && gl.getParameter(gl.RENDERER));
  });
  console.log(`${label}: WebGL renderer ${renderer}`);
  const status = await page.evaluate(() => document.getElementById("viewer-status").hidden);
  check(status, `${label}: the viewer reports no problem`);
  const shaded = await snapshot(page);
  check(shaded.drawn > 0.02 * shaded.total, `${label}: the mesh covers ${shaded.drawn} of ${shaded.total} pixels`);
  for (const key of fields) {
    await page.selectOption("#field", key);
    const s = await snapshot(page);
    check(s.changed > 0.2 * shaded.drawn, `${label}: field ${key} changes ${s.changed} pixels`);
    // The colour bar is the renderer's table, sent by the page: its ends are the diverging
    // map's (Moreland's blue and red, egregium-render colormap.rs) for signed curvature.
    const ends = await page.evaluate(() => {
      const bar = document.querySelector("#legend canvas");
      const px = bar.getContext("2d").getImageData(0, 6, 256, 1).data;
      return [Array.from(px.slice(0, 3)), Array.from(px.slice(1020, 1023))];
    });
    check(
      JSON.stringify(ends) === JSON.stringify([[59, 76, 192], [180, 4, 38]]),
      `${label}: field ${key} has the diverging colour bar ${JSON.stringify(ends)}`,
    );
  }
  await page.selectOption("#field", "");
  const back = await snapshot(page);
  check(back.changed > 0, `${label}: back to no field changes the pixels`);
  const box = await page.locator("#view").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 40, { steps: 4 });
  await page.mouse.up();
  const rotated = await snapshot(page);
  check(rotated.changed > 0.1 * shaded.drawn, `${label}: dragging rotates (${rotated.changed} pixels)`);
  await page.mouse.wheel(0, -600);
  await page.waitForTimeout(50);
  const zoomed = await snapshot(page);
  check(zoomed.drawn > rotated.drawn, `${label}: the wheel zooms in (${rotated.drawn} -> ${zoomed.drawn} pixels)`);
  if (process.env.SCREENSHOT_DIR) {
    await page.selectOption("#field", fields[fields.length - 1] || "");
    await page.dblclick("#view");
    await page.screenshot({ path: join(process.env.SCREENSHOT_DIR, `report-${label}.png`) });
  }
  check(problems.length === 0, `${label}: no console error or warning, no network request ${JSON.stringify(problems)}`);
  await page.close();
}

const started = Date.now();
check(existsSync(egregium), `egregium binary at ${egregium}`);
// playwright-core starts chromium with a fresh temporary profile (--user-data-dir) each run.
// Software WebGL: with --disable-gpu, Chromium 120+ gives WebGL only through SwiftShader,
// and only when it is allowed explicitly.
const swiftshader = process.env.NO_SWIFTSHADER ? [] : ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"];
const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    "--no-sandbox",
    "--disable-gpu",
    ...swiftshader,
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
  ],
});
try {
  await checkReport(browser, makeReport("spot", null), "spot", ["gaussian", "mean"]);
  // An open scan with holes: the boundary is drawn two-sided, the defects listed.
  const holes = makeReport("holes", join(root, "tests/data/patch_holes.ply"));
  check(readFileSync(holes, "utf8").includes("open surface"), "holes: the page says the surface is open");
  await checkReport(browser, holes, "holes", ["mean"]);
} finally {
  await browser.close();
  rmSync(work, { recursive: true, force: true });
}
console.log(`browser tests passed in ${((Date.now() - started) / 1000).toFixed(1)} s`);
