// Opens the report `isokit compare` wrote (DIR/index.html) in headless Chromium, from file://,
// with every other request refused (the report must need no network), waits for the page to load,
// takes a screenshot (DIR/screenshot.png) and checks that every <img> loaded: complete with
// naturalWidth > 0. Exit 77 (ctest: skipped) without playwright-core or Chromium.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { need } from './common.mjs';

await need('playwright-core');
const { chromium } = await import('playwright-core');

const dir = process.argv[2];
if (!dir) {
  console.error('usage: node compare_report.mjs REPORT_DIR');
  process.exit(2);
}
const index = path.resolve(dir, 'index.html');
if (!fs.existsSync(index)) {
  console.error(`${index}: missing (run isokit compare first)`);
  process.exit(1);
}
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.error(`no Chromium at ${chromiumPath}: install the Debian package chromium (scripts/setup.sh --test)`);
  process.exit(77);
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
    '--no-first-run'],
});
const problems = [];
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('pageerror', (e) => problems.push(`page error: ${e}`));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file://')) return route.continue();
    problems.push(`network request refused: ${url}`);
    return route.abort();
  });
  await page.goto(pathToFileURL(index).href, { waitUntil: 'load', timeout: 60000 });
  const images = await page.evaluate(() =>
    Array.from(document.images, (img) => ({ src: img.getAttribute('src'), complete: img.complete, width: img.naturalWidth, height: img.naturalHeight })));
  if (images.length === 0) problems.push('the report shows no images');
  for (const img of images) {
    if (!img.complete || img.width <= 0 || img.height <= 0) problems.push(`image not loaded: ${img.src}`);
    else console.log(`ok ${img.src} ${img.width}x${img.height}`);
  }
  const shot = path.join(dir, 'screenshot.png');
  await page.screenshot({ path: shot, fullPage: true });
  const bytes = fs.statSync(shot).size;
  console.log(`screenshot ${shot} (${bytes} bytes)`);
  if (bytes < 10000) problems.push(`screenshot ${shot} is suspiciously small (${bytes} bytes)`);
} finally {
  await browser.close();
}
for (const p of problems) console.error(p);
process.exit(problems.length ? 1 : 0);
