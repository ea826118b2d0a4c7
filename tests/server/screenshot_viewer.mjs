// Takes docs/images/viewer.png: the viewer on a running server, in headless Chromium.
// usage: node screenshot_viewer.mjs BASE_URL OUT.png   (scripts/docs_images.sh runs it)
import { chromium } from "playwright-core";
import { mkdtempSync, rmSync } from "node:fs";

const [base, out] = process.argv.slice(2);
const dir = mkdtempSync("/tmp/voxel-chromium-shot-");
const context = await chromium.launchPersistentContext(dir, {
  executablePath: "/usr/bin/chromium", headless: true, viewport: { width: 960, height: 540 },
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
});
try {
  const page = await context.newPage();
  await page.goto(`${base}/?dataset=rmnp&x=122.5&y=302&alt=5000&heading=0&pitch=-10&fov=75&distance=490&exaggeration=1.5&quality=high`);
  await page.waitForFunction(() => Number(document.getElementById("view").dataset.frames || 0) >= 1, null, { timeout: 30000 });
  await page.waitForFunction(() => document.getElementById("readout").textContent.includes("lat"), null, { timeout: 10000 }).catch(() => {});
  await page.waitForTimeout(300);
  await page.screenshot({ path: out });
} finally {
  await context.close();
  rmSync(dir, { recursive: true, force: true });
}
