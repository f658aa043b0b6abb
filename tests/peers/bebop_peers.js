// An independent Bebop client (npm node-bebop 0.6.0) against the amaius Bebop emulator at
// 192.168.42.1: discovery, navdata (speed) and battery, the video-enable state, and takeoff and
// land reaching the drone and its flying state coming back. Exits 0 when every answer came, 1
// with the reason otherwise.
const fail = (why) => { console.error(`node-bebop: ${why}`); process.exit(1); };
setTimeout(() => fail("timed out"), 15000);

const bebop = require("node-bebop");
const drone = bebop.createClient();
const next = (name) => new Promise((resolve) => drone.once(name, resolve));
const speed = next("SpeedChanged");
const battery = next("battery");
const videoEnabled = new Promise((resolve) => {
  drone.on("VideoEnableChanged", (state) => { if (state.enabled === "enabled") resolve(state); });
});

drone.connect(async () => {
  const firstSpeed = await speed;
  if (typeof firstSpeed.speedX !== "number") fail(`SpeedChanged ${JSON.stringify(firstSpeed)}`);
  const percent = await battery;
  if (!(percent > 0 && percent <= 100)) fail(`battery ${percent}`);
  drone.MediaStreaming.videoEnable(1);
  await videoEnabled;
  const hovering = next("hovering");
  drone.takeOff();
  await hovering;
  const landed = next("landed");
  drone.land();
  await landed;
  console.log(`node-bebop: speed ${JSON.stringify(firstSpeed)}, battery ${percent}, video enabled, took off and landed`);
  process.exit(0);
});
