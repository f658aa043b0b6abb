// Independent Tello clients (npm tello-drone 3.0.4 and tellojs 0.1.113) against the amaius
// Tello emulator at 192.168.10.1: command, battery?, streamon, and state. Exits 0 when the
// client got its answers, 1 with the reason otherwise.
const which = process.argv[2];
const fail = (why) => { console.error(`${which}: ${why}`); process.exit(1); };
setTimeout(() => fail("timed out"), 15000);

async function telloDrone() {
  const tello = require("tello-drone");
  const drone = tello.connect({ host: "192.168.10.1" });
  const replies = [];
  drone.on("message", (m) => replies.push(m));
  await new Promise((resolve) => drone.on("connection", resolve));
  const state = await new Promise((resolve) => drone.on("state", resolve));
  if (!(state.bat > 0 && state.bat <= 100) || !(state.h > 0)) fail(`state ${JSON.stringify(state)}`);
  await drone.send("battery?");
  await drone.send("streamon");
  await new Promise((resolve) => setTimeout(resolve, 500));
  if (!replies.includes(String(state.bat))) fail(`no battery answer ${state.bat} in ${JSON.stringify(replies)}`);
  console.log(`tello-drone: connected, state h=${state.h} bat=${state.bat}, replies ${JSON.stringify(replies)}`);
  process.exit(0);
}

async function telloJs() {
  const sdk = require("tellojs");
  const connected = await sdk.control.connect();
  if (connected !== "ok") fail(`command answered ${connected}`);
  const battery = await sdk.read.battery();
  const emitter = sdk.receiver.state.bind();
  const state = await new Promise((resolve) => emitter.on("message", resolve));
  if (String(battery).trim() !== String(state.battery)) fail(`battery? answered ${battery}, state says ${state.battery}`);
  console.log(`tellojs: command ${connected}, battery ${battery}, state battery ${state.battery}`);
  process.exit(0);
}

(which === "tello-drone" ? telloDrone() : telloJs()).catch((e) => fail(String(e)));
