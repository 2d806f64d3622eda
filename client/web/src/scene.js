// The three.js scene: one mesh per chunk in world metres, lit by a headlamp (a spot
// and a point light riding with the camera) and faded by fog of the clear colour, so
// that depth reads in a dark cave. Rock colour is per vertex: floors (normals up)
// warmer and lighter than walls, ceilings darker, with a little positional variation.
import * as THREE from "three";
import { kPositionScale } from "./chunk_codec.js";

// The clear colour; the end-to-end test counts the pixels that differ from it.
export const kClearColour = 0x07090c;

export class CaveScene {
  constructor(canvas, options) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, options.pixelRatio ?? 1));
    this.renderer.setClearColor(kClearColour);
    this.scene = new THREE.Scene();
    this.scene.fog = new THREE.Fog(kClearColour, options.fogNear, options.fogFar);
    this.camera = new THREE.PerspectiveCamera(70, 1, 0.1, options.fogFar * 1.5);
    this.scene.add(this.camera);
    // The headlamp: a spot for the beam and a weaker point light for the spill around it.
    const spot = new THREE.SpotLight(0xfff0d8, 22, 0, Math.PI / 4.5, 0.6, 1);
    spot.position.set(0.15, 0.25, 0);
    spot.target.position.set(0, 0, -1);
    this.camera.add(spot, spot.target);
    this.camera.add(new THREE.PointLight(0xffe6c4, 6, 0, 1));
    this.scene.add(new THREE.HemisphereLight(0x6a7a90, 0x2a2018, 0.6));
    this.material = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.FrontSide });
    this.meshes = new Map();
    this.triangles = 0;
    this.resize();
  }

  resize() {
    const canvas = this.renderer.domElement;
    const w = canvas.clientWidth || window.innerWidth, h = canvas.clientHeight || window.innerHeight;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // `mesh` as decoded by chunk_codec.js, `normals` its welded float normals.
  addChunk(name, mesh, normals, voxelSize) {
    this.removeChunk(name);
    const V = mesh.normals.length;
    const S = mesh.chunkSize * kPositionScale;
    const origin = [mesh.key.x * S, mesh.key.y * S, mesh.key.z * S];
    const scale = voxelSize / kPositionScale;
    const positions = new Float32Array(3 * V);
    const colours = new Float32Array(3 * V);
    for (let v = 0; v < V; ++v) {
      for (let a = 0; a < 3; ++a) positions[3 * v + a] = (origin[a] + mesh.positions[3 * v + a]) * scale;
      rockColour(positions, normals, v, colours);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute("normal", new THREE.BufferAttribute(normals, 3));
    geometry.setAttribute("color", new THREE.BufferAttribute(colours, 3));
    geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
    geometry.computeBoundingSphere();
    const object = new THREE.Mesh(geometry, this.material);
    object.matrixAutoUpdate = false;
    this.scene.add(object);
    this.meshes.set(name, object);
    this.triangles += mesh.indices.length / 3;
  }

  removeChunk(name) {
    const object = this.meshes.get(name);
    if (!object) return;
    this.scene.remove(object);
    object.geometry.dispose();
    this.meshes.delete(name);
    this.triangles -= object.geometry.index.count / 3;
  }

  // Distance (metres) from `origin` along `direction` to the first surface, or
  // Infinity within `far`.
  castRay(origin, direction, far) {
    const ray = new THREE.Raycaster(new THREE.Vector3(...origin), new THREE.Vector3(...direction).normalize(), 0, far);
    ray.firstHitOnly = true;
    const hits = ray.intersectObjects([...this.meshes.values()], false);
    return hits.length ? hits[0].distance : Infinity;
  }

  render() { this.renderer.render(this.scene, this.camera); }
}

// Floors (normal up) sandy, walls grey-brown, ceilings darker; +-8 % by a hash of the
// position so that large faces are not flat.
function rockColour(positions, normals, v, out) {
  const up = normals[3 * v + 1];
  const t = (up + 1) / 2;  // 0 ceiling .. 1 floor
  const x = positions[3 * v], y = positions[3 * v + 1], z = positions[3 * v + 2];
  const jitter = 0.92 + 0.16 * fract(Math.sin(x * 12.9898 + y * 78.233 + z * 37.719) * 43758.5453);
  out[3 * v] = (0.34 + 0.30 * t) * jitter;
  out[3 * v + 1] = (0.30 + 0.24 * t) * jitter;
  out[3 * v + 2] = (0.27 + 0.14 * t) * jitter;
}

const fract = (x) => x - Math.floor(x);
