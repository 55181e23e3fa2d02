// Opens a Meshcat replay (static HTML) in headless Chromium with SwiftShader
// WebGL and checks what a person would see:
//   no page errors; the scene tree holds the vehicle, the flown path, the
//   waypoints and the rooms; ceilings are hidden; the camera looks down on
//   the building; the animation is loaded, paused, and moves the vehicle
//   when stepped; the screenshot's centre is not a single colour.
//
//   node replay_test.mjs REPLAY.html EXPECT.json SCREENSHOT.png
//
// EXPECT.json is what make_replay.py prints. Exit code 0 when every check
// passes, 1 otherwise; one line per check on stdout.
import { readFileSync, writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import chromium from '@sparticuz/chromium';
import puppeteer from 'puppeteer-core';

const [htmlPath, expectPath, screenshotPath] = process.argv.slice(2);
if (!htmlPath || !expectPath || !screenshotPath) {
  console.error('usage: node replay_test.mjs REPLAY.html EXPECT.json SCREENSHOT.png');
  process.exit(2);
}
const expect = JSON.parse(readFileSync(expectPath, 'utf8'));

const failures = [];
function check(name, ok, detail) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail === undefined ? '' : ': ' + JSON.stringify(detail)}`);
  if (!ok) failures.push(name);
}

const browser = await puppeteer.launch({
  args: chromium.args,
  executablePath: await chromium.executablePath(),
  headless: 'shell',
  defaultViewport: { width: 1024, height: 768 },
});
try {
  const page = await browser.newPage();
  const pageErrors = [];
  page.on('pageerror', (err) => pageErrors.push(String(err)));
  page.on('console', (msg) => { if (msg.type() === 'error') pageErrors.push(msg.text()); });

  await page.goto(pathToFileURL(htmlPath).href, { waitUntil: 'load', timeout: 120000 });
  // The page decodes its scene and animation asynchronously after load.
  await page.waitForFunction(
    () => window.viewer && viewer.animator && viewer.animator.duration > 0 &&
      viewer.animator.actions.every((a) => a.isScheduled()),
    { timeout: 120000, polling: 250 });
  await page.waitForNetworkIdle({ idleTime: 500, timeout: 60000 }).catch(() => {});

  // Scene-tree lookups that never create nodes (SceneNode.find would).
  const tree = await page.evaluate((exp) => {
    const node = (path) => {
      let n = viewer.scene_tree;
      for (const name of path) {
        if (!n.children || !(name in n.children)) return null;
        n = n.children[name];
      }
      return n;
    };
    const meshes = (n) => {
      let count = 0;
      if (n) n.object.traverse((o) => { if (o.isMesh || o.isLine || o.isPoints) count += 1; });
      return count;
    };
    const vehicle = node(exp.vehicle.split('/'));
    const rooms = node(exp.rooms);
    const ceiling = node(exp.ceiling);
    const path = node(exp.path);
    const waypoints = node(['flight', 'waypoints']);
    const cam = viewer.camera.position;  // three.js frame: y up
    return {
      vehicle_meshes: meshes(vehicle),
      room_meshes: meshes(rooms),
      path_lines: meshes(path),
      waypoints: waypoints ? Object.keys(waypoints.children).length : 0,
      ceiling_exists: ceiling !== null,
      ceiling_visible: ceiling ? ceiling.object.visible : null,
      camera_height_m: new viewer.camera.position.constructor().setFromMatrixPosition(viewer.camera.matrixWorld).y,
      camera_local: [cam.x, cam.y, cam.z],
      playing: viewer.animator.playing,
      duration_s: viewer.animator.duration,
      gui_open: !viewer.gui.closed,
    };
  }, expect);

  check('scene holds the vehicle', tree.vehicle_meshes > 0, tree.vehicle_meshes);
  check('scene holds the rooms', tree.room_meshes > 0, tree.room_meshes);
  check('scene holds the path', tree.path_lines > 0, tree.path_lines);
  check('scene holds every waypoint', tree.waypoints === expect.waypoints, tree.waypoints);
  check('ceilings hidden, with a toggle', tree.ceiling_exists && tree.ceiling_visible === false, tree.ceiling_visible);
  check('camera above the building', tree.camera_height_m > 3.0, tree.camera_height_m);
  check('animation loaded with the flight duration',
    Math.abs(tree.duration_s - expect.duration_s) < 0.5, [tree.duration_s, expect.duration_s]);
  check('animation paused, ready to play', tree.playing === false, tree.playing);
  check('control panel open', tree.gui_open, tree.gui_open);

  // Step the animation: the vehicle must move between its first and middle frames.
  const vehicleAt = (t) => page.evaluate((t, vpath) => {
    viewer.animator.seek(t);
    let n = viewer.scene_tree;
    for (const name of vpath) n = n.children[name];
    let mesh = null;
    n.object.traverse((o) => { if (!mesh && o.isMesh) mesh = o; });
    mesh.updateWorldMatrix(true, false);  // parents too: they hold the animated pose
    const p = new mesh.position.constructor().setFromMatrixPosition(mesh.matrixWorld);
    return [p.x, p.y, p.z];
  }, t, expect.vehicle.split('/'));
  const p0 = await vehicleAt(0.0);
  const p1 = await vehicleAt(0.5 * expect.duration_s);
  const moved = Math.hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
  check('stepping the paused animation moves the vehicle', moved > 0.5, moved);
  await vehicleAt(0.0);

  // Play for a second: the clock must move the vehicle off its start.
  await page.evaluate(() => viewer.animator.play());
  await new Promise((r) => setTimeout(r, 1500));
  const played = await page.evaluate(() => { viewer.animator.pause(); return viewer.animator.actions[0].time; });
  check('play advances the animation', played > 0.2, played);
  await vehicleAt(0.0);

  await new Promise((r) => setTimeout(r, 1000));
  const shot = await page.screenshot({ encoding: 'base64' });
  writeFileSync(screenshotPath, Buffer.from(shot, 'base64'));
  // Count distinct colours in the central quarter of the screenshot.
  const colours = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(img.width / 4, img.height / 4, img.width / 2, img.height / 2).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  }, shot);
  check('screenshot centre is not a single colour', colours > 16, colours);
  check('no page errors', pageErrors.length === 0, pageErrors.slice(0, 5));
} finally {
  await browser.close();
}
if (failures.length) {
  console.log(`${failures.length} check(s) failed: ${failures.join('; ')}`);
  process.exit(1);
}
console.log('all checks passed');
