// Checks the plantshadow ONVIF emulator with a third-party client, the npm
// package `onvif` (agsh/onvif 0.8.x): connect (GetSystemDateAndTime, GetServices
// or GetCapabilities, GetProfiles, GetVideoSources), read profiles and status,
// absoluteMove in the generic space, poll getStatus until IDLE, check the new
// position. Usage: node check_emulator.js PORT USER  (password from
// PLANTSHADOW_CAMERA_PASSWORD). Exit code 0 on success; prints one JSON line.
'use strict';
const { Cam } = require('onvif');

const port = parseInt(process.argv[2], 10);
const username = process.argv[3];
const password = process.env.PLANTSHADOW_CAMERA_PASSWORD;
const deadline = setTimeout(() => { console.error('check_emulator: timed out'); process.exit(3); }, 20000);

function fail(step, err) {
  console.error(`check_emulator: ${step} failed: ${err && err.message ? err.message : err}`);
  process.exit(1);
}

const cam = new Cam({ hostname: '127.0.0.1', port, username, password, timeout: 5000 }, function (err) {
  if (err) return fail('connect', err);
  if (!this.profiles || this.profiles.length < 1) return fail('profiles', 'no profiles');
  if (!this.activeSource || !this.activeSource.ptz) return fail('activeSource', 'no PTZ in the active source');
  const target = { x: 0.5, y: -0.5, zoom: 0.25 };
  this.getStatus({}, (err, before) => {
    if (err) return fail('getStatus', err);
    this.absoluteMove(target, (err) => {
      if (err) return fail('absoluteMove', err);
      const poll = () => this.getStatus({}, (err, status) => {
        if (err) return fail('getStatus', err);
        const moving = JSON.stringify(status.moveStatus).includes('MOVING');
        if (moving) return setTimeout(poll, 20);
        const p = status.position;
        const ok = Math.abs(p.x - target.x) < 1e-3 && Math.abs(p.y - target.y) < 1e-3 &&
                   Math.abs(p.zoom - target.zoom) < 1e-3;
        console.log(JSON.stringify({ profiles: this.profiles.length, before: before.position, after: p, ok }));
        clearTimeout(deadline);
        process.exit(ok ? 0 : 2);
      });
      poll();
    });
  });
});
cam.on('error', (e) => fail('socket', e));
