// hormodular 3-D replay viewer: a robot of REPY modules posed frame by frame from a
// recording (base pose + joint angles), drawn with three.js (the global THREE of the vendored
// bundle). A classic script, so pages work from file:// too. The world is Z-up, metres.
//
//   const viewer = HormodularViewer.mount(element, { model, recording });
//   viewer.setTime(1.5); viewer.play(); viewer.pause(); viewer.bodyWorldPositions();
"use strict";

(function () {
  const SPEEDS = [0.25, 0.5, 1, 2, 4];
  const BACKGROUND = 0xeef2f6;
  const instances = []; // live viewers, newest last

  function decodeBase64(text) {
    const bytes = atob(text);
    const buffer = new Uint8Array(bytes.length);
    for (let i = 0; i < bytes.length; i += 1) buffer[i] = bytes.charCodeAt(i);
    return buffer.buffer;
  }

  function element(tag, className, text) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    if (text !== undefined) node.textContent = text;
    return node;
  }

  // Index of the last frame at or before t (binary search over increasing times).
  function frameAt(times, t) {
    let low = 0;
    let high = times.length - 1;
    if (t <= times[0]) return 0;
    if (t >= times[high]) return high;
    while (high - low > 1) {
      const mid = (low + high) >> 1;
      if (times[mid] <= t) low = mid; else high = mid;
    }
    return low;
  }

  class ReplayViewer {
    constructor(container, data) {
      this.container = container;
      this.model = data.model;
      this.recording = data.recording;
      this.times = this.recording.t;
      this.duration = this.times[this.times.length - 1];
      this.time = 0;
      this.speed = 1;
      this.playing = false;
      this.follow = true;
      this._last = null;
      this._buildDom();
      this._buildScene();
      this._buildRobot();
      this._buildTrail();
      this.setTime(0);
      this._frameCamera();
      this._resize();
      this._observer = new ResizeObserver(() => this._resize());
      this._observer.observe(this.stage);
      this.renderer.setAnimationLoop((now) => this._tick(now));
      this.play();
      instances.push(this);
      container.dataset.ready = "true";
    }

    // ---------------------------------------------------------------- DOM and controls
    _buildDom() {
      const root = this.container;
      root.classList.add("hv-viewer");
      root.replaceChildren();
      this.stage = element("div", "hv-stage");
      this.tooltip = element("div", "hv-tooltip");
      this.tooltip.hidden = true;
      this.stage.append(this.tooltip);
      const bar = element("div", "hv-controls");
      this.playButton = element("button", "hv-play", "Pause");
      this.playButton.type = "button";
      this.playButton.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
      this.scrubber = element("input", "hv-scrub");
      Object.assign(this.scrubber, { type: "range", min: "0", max: String(this.duration), step: "any", value: "0" });
      this.scrubber.setAttribute("aria-label", "time");
      this.scrubber.addEventListener("input", () => {
        this.pause();
        this.setTime(Number(this.scrubber.value));
      });
      this.clock = element("span", "hv-clock");
      this.speedSelect = element("select", "hv-speed");
      this.speedSelect.setAttribute("aria-label", "playback speed");
      for (const speed of SPEEDS) this.speedSelect.append(new Option(`${speed}×`, String(speed), speed === 1, speed === 1));
      this.speedSelect.addEventListener("change", () => { this.speed = Number(this.speedSelect.value); });
      const followLabel = element("label", "hv-follow");
      this.followBox = element("input");
      this.followBox.type = "checkbox";
      this.followBox.checked = true;
      this.followBox.addEventListener("change", () => { this.follow = this.followBox.checked; });
      followLabel.append(this.followBox, " follow");
      bar.append(this.playButton, this.scrubber, this.clock, this.speedSelect, followLabel);
      const info = element("div", "hv-info");
      const rec = this.recording;
      info.textContent = `${this.model.robot} · ${rec.engine} · ${this.model.bodies.length / 2} modules · ` +
        `${this.duration.toFixed(1)} s at ${rec.fps} fps` + (rec.base ? "" : " · base not recorded");
      root.append(this.stage, bar, info);
    }

    // ---------------------------------------------------------------------- the scene
    _buildScene() {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
      this.stage.prepend(this.renderer.domElement);
      this.scene = new THREE.Scene();
      this.scene.background = new THREE.Color(BACKGROUND);
      this.camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
      this.camera.up.set(0, 0, 1);
      this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
      this.controls.enableDamping = false;
      this.controls.addEventListener("change", () => { this._dirty = true; });
      this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667766, 2.2));
      const sun = new THREE.DirectionalLight(0xffffff, 1.6);
      sun.position.set(0.6, -0.8, 1.4);
      this.scene.add(sun);
      const com = this.recording.com.length ? this.recording.com : [[0, 0, 0, 0]];
      const xs = com.map((row) => row[1]);
      const ys = com.map((row) => row[2]);
      const reach = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
      const size = Math.max(1, 0.2 * Math.ceil((reach + 0.6) / 0.2));
      const grid = new THREE.GridHelper(size, Math.round(size / 0.05), 0x8a94a6, 0xc9d0da);
      grid.rotation.x = Math.PI / 2; // GridHelper lies in XZ; the world is Z-up
      grid.position.set(0.5 * (Math.max(...xs) + Math.min(...xs)), 0.5 * (Math.max(...ys) + Math.min(...ys)), 0);
      this.grid = grid;
      this.scene.add(grid);
    }

    _buildRobot() {
      const model = this.model;
      const loader = new THREE.STLLoader();
      const geometries = {};
      const materials = {};
      for (const [half, text] of Object.entries(model.meshes)) {
        geometries[half] = loader.parse(decodeBase64(text));
        geometries[half].computeVertexNormals();
        materials[half] = new THREE.MeshStandardMaterial({ color: model.colours[half], roughness: 0.7, metalness: 0.05 });
      }
      this.hinge = new THREE.Vector3().fromArray(model.hinge_origin);
      this.bodies = model.bodies.map((body) => {
        const group = new THREE.Group();
        const r = body.rotation;
        const rotation = new THREE.Matrix4().set(r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0, 0, 0, 0, 1);
        // Module-frame point v sits at R (v - hinge) in the body frame.
        const mesh = new THREE.Mesh(geometries[body.half], materials[body.half].clone());
        mesh.applyMatrix4(rotation);
        mesh.position.copy(this.hinge.clone().applyMatrix4(rotation).negate());
        mesh.userData = { module: body.module, half: body.half };
        group.add(mesh);
        group.userData.mesh = mesh;
        return group;
      });
      this.robot = new THREE.Group();
      this.robot.add(this.bodies[0]);
      this.hinges = [];
      for (const joint of model.joints) {
        const parent = this.bodies[joint.parent];
        const child = this.bodies[joint.child];
        const offset = new THREE.Vector3().fromArray(model.bodies[joint.child].origin)
          .sub(new THREE.Vector3().fromArray(model.bodies[joint.parent].origin));
        child.position.copy(offset);
        parent.add(child);
        if (joint.kind === "revolute") {
          this.hinges.push({ body: child, axis: new THREE.Vector3().fromArray(joint.axis).normalize(), module: joint.module });
        }
      }
      this.scene.add(this.robot);
      this.meshes = this.bodies.map((group) => group.userData.mesh);
      this.raycaster = new THREE.Raycaster();
      this.pointer = new THREE.Vector2();
      this.renderer.domElement.addEventListener("pointermove", (event) => this._hover(event));
      this.renderer.domElement.addEventListener("pointerleave", () => this._highlight(null));
    }

    _buildTrail() {
      const com = this.recording.com;
      const positions = new Float32Array(Math.max(1, com.length) * 3);
      com.forEach((row, i) => positions.set([row[1], row[2], row[3]], 3 * i));
      const trail = new THREE.BufferGeometry();
      trail.setAttribute("position", new THREE.BufferAttribute(positions, 3));
      this.trail = new THREE.Line(trail, new THREE.LineBasicMaterial({ color: 0x2563eb }));
      const shadowPositions = positions.slice();
      for (let i = 2; i < shadowPositions.length; i += 3) shadowPositions[i] = 0.0005;
      const shadow = new THREE.BufferGeometry();
      shadow.setAttribute("position", new THREE.BufferAttribute(shadowPositions, 3));
      this.trailShadow = new THREE.Line(shadow, new THREE.LineBasicMaterial({ color: 0x93c5fd }));
      this.comTimes = com.map((row) => row[0]);
      this.scene.add(this.trail, this.trailShadow);
    }

    // ------------------------------------------------------------------------ posing
    // Pose the robot at time t: interpolated base pose and joint angles.
    setTime(t) {
      const rec = this.recording;
      this.time = Math.min(Math.max(0, t), this.duration);
      const k = frameAt(this.times, this.time);
      const next = Math.min(k + 1, this.times.length - 1);
      const span = this.times[next] - this.times[k];
      const w = span > 0 ? (this.time - this.times[k]) / span : 0;
      const root = this.bodies[0];
      if (rec.base) {
        const a = rec.base[k];
        const b = rec.base[next];
        root.position.set(a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]));
        const qa = new THREE.Quaternion(a[3], a[4], a[5], a[6]);
        root.quaternion.copy(qa.slerp(new THREE.Quaternion(b[3], b[4], b[5], b[6]), w));
      } else {
        const origin = this.model.bodies[0].origin;
        root.position.set(origin[0], origin[1], -this.model.lowest_z);
        root.quaternion.identity();
      }
      const ja = rec.joints_deg[k];
      const jb = rec.joints_deg[next];
      for (const hinge of this.hinges) {
        const deg = ja[hinge.module] + w * (jb[hinge.module] - ja[hinge.module]);
        hinge.body.quaternion.setFromAxisAngle(hinge.axis, (deg * Math.PI) / 180);
      }
      this.robot.updateMatrixWorld(true);
      this._dirty = true;
      this.frame = k;
      if (this.comTimes.length) {
        const shown = frameAt(this.comTimes, this.time) + 1;
        this.trail.geometry.setDrawRange(0, shown);
        this.trailShadow.geometry.setDrawRange(0, shown);
      }
      this.scrubber.value = String(this.time);
      this.clock.textContent = `${this.time.toFixed(2)} / ${this.duration.toFixed(2)} s`;
      if (this.follow) this._followRobot();
    }

    // World positions of the body frames (module hinge points), in model.bodies order.
    bodyWorldPositions() {
      this.robot.updateMatrixWorld(true);
      return this.bodies.map((group) => group.getWorldPosition(new THREE.Vector3()).toArray());
    }

    play() {
      if (this.time >= this.duration) this.setTime(0);
      this.playing = true;
      this._last = null;
      this.playButton.textContent = "Pause";
    }

    pause() {
      this.playing = false;
      this.playButton.textContent = "Play";
    }

    // Stop drawing and free the WebGL context (browsers allow only a few at once).
    dispose() {
      this.renderer.setAnimationLoop(null);
      this._observer.disconnect();
      this.controls.dispose();
      this.renderer.dispose();
      this.renderer.forceContextLoss();
      this.container.replaceChildren();
      delete this.container.dataset.ready;
      instances.splice(instances.indexOf(this), 1);
    }

    render() {
      this.controls.update();
      this.renderer.render(this.scene, this.camera);
    }

    // Draws only when something changed (software WebGL is expensive when idle).
    _tick(now) {
      if (this.playing) {
        if (this._last !== null) {
          let t = this.time + (this.speed * (now - this._last)) / 1000;
          if (t > this.duration) t = 0; // loop
          this.setTime(t);
        }
        this._last = now;
      }
      if (this._dirty) {
        this._dirty = false;
        this.render();
      }
    }

    // ------------------------------------------------------------------------ camera
    _robotCentre() {
      return new THREE.Box3().setFromObject(this.robot).getCenter(new THREE.Vector3());
    }

    _frameCamera() {
      const box = new THREE.Box3().setFromObject(this.robot);
      const centre = box.getCenter(new THREE.Vector3());
      const radius = Math.max(0.12, box.getSize(new THREE.Vector3()).length());
      this.controls.target.copy(centre);
      this.camera.position.copy(centre).add(new THREE.Vector3(0.62, -0.86, 0.6).multiplyScalar(radius));
      this.camera.lookAt(centre);
      this._followed = centre.clone();
      this.controls.update();
    }

    // Keep the orbit: move camera and target with the robot's centre.
    _followRobot() {
      if (!this._followed) return;
      const centre = this._robotCentre();
      centre.z = this._followed.z;
      const delta = centre.clone().sub(this._followed);
      this.camera.position.add(delta);
      this.controls.target.add(delta);
      this._followed = centre;
    }

    _resize() {
      const width = Math.max(1, this.stage.clientWidth);
      const height = Math.max(1, this.stage.clientHeight);
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / height;
      this.camera.updateProjectionMatrix();
      this.render();
    }

    // ------------------------------------------------------------------------- hover
    _hover(event) {
      const rect = this.renderer.domElement.getBoundingClientRect();
      this.pointer.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
      this.raycaster.setFromCamera(this.pointer, this.camera);
      const hit = this.raycaster.intersectObjects(this.meshes, false)[0];
      this._highlight(hit ? hit.object : null);
      this._dirty = true;
      if (hit) {
        const { module, half } = hit.object.userData;
        this.tooltip.textContent = `module ${module} (${half} half)`;
        this.tooltip.style.left = `${event.clientX - rect.left + 12}px`;
        this.tooltip.style.top = `${event.clientY - rect.top + 12}px`;
      }
    }

    // Highlight every mesh of the module under the pointer (both halves).
    _highlight(mesh) {
      const module = mesh ? mesh.userData.module : null;
      for (const other of this.meshes) {
        other.material.emissive.setHex(other.userData.module === module ? 0x2255aa : 0x000000);
      }
      this.tooltip.hidden = mesh === null;
      this.hovered = module;
    }
  }

  window.HormodularViewer = {
    ReplayViewer,
    instances,
    mount(container, data) {
      return new ReplayViewer(container, data);
    },
  };
})();
