// Camera controls: first-person ("walk": WASD or arrows to move, Q/E or PageDown/PageUp
// down and up, Shift to run, mouse drag or pointer lock to look) and orbit (three.js
// OrbitControls around the point the camera looked at). O toggles. The camera flies:
// there is no collision with the rock.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

const kWalkSpeed = 4;   // m/s
const kRunFactor = 4;
const kLookRadiansPerPixel = 0.003;

export class CameraControls {
  constructor(camera, element) {
    this.camera = camera;
    this.element = element;
    this.mode = "walk";
    this.yaw = 0;
    this.pitch = 0;
    this.keys = new Set();
    this.dragging = false;
    this.touched = false;  // the user moved the camera: the page stops choosing a view
    this.orbit = new OrbitControls(camera, element);
    this.orbit.enabled = false;
    this.orbit.enableDamping = true;
    window.addEventListener("keydown", (e) => this.#onKey(e, true));
    window.addEventListener("keyup", (e) => this.#onKey(e, false));
    window.addEventListener("blur", () => this.keys.clear());
    element.addEventListener("mousedown", (e) => {
      if (this.mode !== "walk" || e.button !== 0) return;
      this.dragging = true;
      if (e.detail === 2) element.requestPointerLock?.();  // double click: lock the pointer
    });
    window.addEventListener("mouseup", () => { this.dragging = false; });
    window.addEventListener("mousemove", (e) => {
      if (this.mode !== "walk") return;
      if (!this.dragging && document.pointerLockElement !== element) return;
      this.touched = true;
      this.yaw -= e.movementX * kLookRadiansPerPixel;
      this.pitch = Math.max(-1.5, Math.min(1.5, this.pitch - e.movementY * kLookRadiansPerPixel));
    });
  }

  // Puts the camera at `position` looking along yaw (radians about +y, 0 = -z) and pitch.
  setPose(position, yaw, pitch = 0) {
    this.camera.position.set(...position);
    this.yaw = yaw;
    this.pitch = pitch;
    this.#applyLook();
  }

  setMode(mode) {
    if (mode === this.mode) return;
    this.mode = mode;
    this.orbit.enabled = mode === "orbit";
    if (mode === "orbit") {
      const ahead = new THREE.Vector3(0, 0, -8).applyQuaternion(this.camera.quaternion);
      this.orbit.target.copy(this.camera.position).add(ahead);
      this.orbit.update();
    } else {
      const e = new THREE.Euler().setFromQuaternion(this.camera.quaternion, "YXZ");
      this.yaw = e.y;
      this.pitch = e.x;
    }
  }

  update(dt) {
    if (this.mode === "orbit") {
      this.orbit.update();
      return;
    }
    const k = this.keys;
    const forward = (k.has("KeyW") || k.has("ArrowUp") ? 1 : 0) - (k.has("KeyS") || k.has("ArrowDown") ? 1 : 0);
    const right = (k.has("KeyD") || k.has("ArrowRight") ? 1 : 0) - (k.has("KeyA") || k.has("ArrowLeft") ? 1 : 0);
    const up = (k.has("KeyE") || k.has("PageUp") ? 1 : 0) - (k.has("KeyQ") || k.has("PageDown") ? 1 : 0);
    this.#applyLook();
    if (forward || right || up) {
      const speed = kWalkSpeed * (k.has("ShiftLeft") || k.has("ShiftRight") ? kRunFactor : 1) * dt;
      const dir = new THREE.Vector3(right, 0, -forward).applyQuaternion(this.camera.quaternion);
      dir.y += up;
      if (dir.lengthSq() > 0) this.camera.position.addScaledVector(dir.normalize(), speed);
    }
  }

  #applyLook() {
    this.camera.quaternion.setFromEuler(new THREE.Euler(this.pitch, this.yaw, 0, "YXZ"));
  }

  #onKey(e, down) {
    if (e.target instanceof HTMLInputElement) return;
    if (down && e.code === "KeyO") this.setMode(this.mode === "walk" ? "orbit" : "walk");
    if (down) { this.keys.add(e.code); this.touched = true; } else this.keys.delete(e.code);
  }
}
