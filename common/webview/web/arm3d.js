// The arm in 3-D (docs/webview.md): forward kinematics of the configured model (/model), in
// the page's own code, from the joints of each snapshot's teleop/arm/state; three.js
// (Debian's libjs-three) draws the links, the joints, the flange and the target. The
// flange position the page computes is exposed as window.teleopView.arm, beside the one
// the arm server published (ee_pose), so that a test can compare the two implementations.
'use strict';

const Arm3d = (() => {
  // 4 x 4 transforms as arrays of 16, row by row.
  const I = () => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  function mul(a, b) {
    const c = new Array(16).fill(0);
    for (let r = 0; r < 4; ++r)
      for (let k = 0; k < 4; ++k) {
        const v = a[4 * r + k];
        if (v !== 0) for (let j = 0; j < 4; ++j) c[4 * r + j] += v * b[4 * k + j];
      }
    return c;
  }
  const rotX = (t) => [1, 0, 0, 0, 0, Math.cos(t), -Math.sin(t), 0, 0, Math.sin(t), Math.cos(t), 0, 0, 0, 0, 1];
  const rotZ = (t) => [Math.cos(t), -Math.sin(t), 0, 0, Math.sin(t), Math.cos(t), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const trans = (x, y, z) => [1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1];
  const origin = (t) => [t[3], t[7], t[11]];
  const zAxis = (t) => [t[2], t[6], t[10]];

  /// The chain at joint angles q: the points a drawing follows (each joint's frame and the
  /// corner between its d and a offsets), the joints (position, axis) and the flange.
  function forward(model, q) {
    let t = I();
    const points = [origin(t)];
    const joints = [];
    model.joints.forEach((j, i) => {
      const theta = q[i] + j.theta_offset_rad;
      if (model.convention === 'modified') {
        // T = Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d); the joint turns about the
        // z of the frame after Rot_z.
        t = mul(t, mul(rotX(j.alpha_rad), trans(j.a_m, 0, 0)));
        points.push(origin(t));
        t = mul(t, rotZ(theta));
        joints.push({ p: origin(t), axis: zAxis(t) });
        t = mul(t, trans(0, 0, j.d_m));
      } else {
        // T = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha); the joint turns about the
        // z of the frame before it.
        joints.push({ p: origin(t), axis: zAxis(t) });
        t = mul(t, mul(rotZ(theta), trans(0, 0, j.d_m)));
        points.push(origin(t));
        t = mul(t, mul(trans(j.a_m, 0, 0), rotX(j.alpha_rad)));
      }
      points.push(origin(t));
    });
    const flange = mul(t, model.flange);
    points.push(origin(flange));
    return { points, joints, flange };
  }

  const GREY = 0x78909c, JOINT = 0x1565c0, EE = 0x2e7d32, TARGET = 0xd32f2f, MEASURED = 0xff8f00;

  function create(container, model) {
    const width = container.clientWidth, height = container.clientHeight;
    const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(width, height);
    renderer.setClearColor(0xf7f9fb);
    container.appendChild(renderer.domElement);
    renderer.domElement.id = 'arm3d-canvas';
    const scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.7);
    sun.position.set(2, -3, 4);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(40, width / height, 0.01, 50);
    camera.up.set(0, 0, 1);  // the arm's base frame: z up
    const grid = new THREE.GridHelper(2, 20, 0x90a4ae, 0xcfd8dc);
    grid.rotation.x = Math.PI / 2;  // the floor, z = 0
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.25));

    const material = (c, opacity) => new THREE.MeshLambertMaterial(
      { color: c, transparent: opacity < 1, opacity: opacity === undefined ? 1 : opacity });
    const reach = model.joints.reduce((s, j) => s + Math.abs(j.a_m) + Math.abs(j.d_m), 0) + 0.2;
    const r = Math.max(0.015, 0.022 * reach);
    const links = [], joints = [];
    const cylinder = new THREE.CylinderGeometry(1, 1, 1, 16);  // along y, scaled per link
    const ball = new THREE.SphereGeometry(1, 20, 14);
    for (let i = 0; i < 2 * model.joints.length + 1; ++i) {
      const m = new THREE.Mesh(cylinder, material(GREY));
      scene.add(m);
      links.push(m);
    }
    for (let i = 0; i < model.joints.length; ++i) {
      const m = new THREE.Mesh(cylinder, material(JOINT));
      m.scale.set(1.2 * r, 2.0 * r, 1.2 * r);
      scene.add(m);
      joints.push(m);
    }
    const ee = new THREE.Mesh(ball, material(EE));
    ee.scale.setScalar(1.3 * r);
    scene.add(ee);
    const eeAxes = new THREE.AxesHelper(4 * r);
    scene.add(eeAxes);
    const target = new THREE.Mesh(ball, material(TARGET, 0.45));
    target.scale.setScalar(2.2 * r);
    scene.add(target);
    const targetAxes = new THREE.AxesHelper(5 * r);
    scene.add(targetAxes);
    const measured = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), material(MEASURED));
    measured.scale.setScalar(1.2 * r);
    scene.add(measured);

    const Y = new THREE.Vector3(0, 1, 0);
    function place(mesh, a, b, radius) {
      const va = new THREE.Vector3(...a), vb = new THREE.Vector3(...b);
      const d = vb.clone().sub(va);
      const len = d.length();
      mesh.visible = len > 1e-6;
      if (!mesh.visible) return;
      mesh.position.copy(va).add(vb).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(Y, d.normalize());
      mesh.scale.set(radius, len, radius);
    }
    function pose(mesh, p, q) {  // p: [x, y, z], q: [w, x, y, z]
      mesh.position.set(p[0], p[1], p[2]);
      if (q) mesh.quaternion.set(q[1], q[2], q[3], q[0]);
    }
    const fromMatrix = (m) => new THREE.Quaternion().setFromRotationMatrix(new THREE.Matrix4().set(...m));

    // A camera on a sphere around the arm; dragging turns it (the view only: nothing is sent).
    let azimuth = -0.9, elevation = 0.45, drag = null;
    const centre = new THREE.Vector3(0.2, 0, 0.4);
    const distance = 1.3 * Math.max(0.8, reach);
    function aim() {
      camera.position.set(centre.x + distance * Math.cos(elevation) * Math.cos(azimuth),
                          centre.y + distance * Math.cos(elevation) * Math.sin(azimuth),
                          centre.z + distance * Math.sin(elevation));
      camera.lookAt(centre);
    }
    renderer.domElement.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; });
    window.addEventListener('pointerup', () => { drag = null; });
    window.addEventListener('pointermove', (e) => {
      if (!drag) return;
      azimuth -= 0.01 * (e.clientX - drag[0]);
      elevation = Math.max(-0.2, Math.min(1.5, elevation + 0.01 * (e.clientY - drag[1])));
      drag = [e.clientX, e.clientY];
      aim();
      renderer.render(scene, camera);
    });
    aim();
    let frames = 0, drawnKey = null;

    /// Sets the arm to `arm` (the snapshot's) and returns the page's flange pose, or null;
    /// draws a frame only when `draw` and something changed (software WebGL is not cheap).
    function update(arm, draw) {
      if (!arm || !arm.joints || arm.joints.length !== model.joints.length) {
        if (draw && drawnKey !== 'none') {
          renderer.render(scene, camera);
          ++frames;
          drawnKey = 'none';
        }
        return null;
      }
      const k = forward(model, arm.joints);
      const key = JSON.stringify([arm.joints, arm.target, arm.ee_pose]);
      if (!draw || key === drawnKey) return { position: origin(k.flange), matrix: k.flange };
      drawnKey = key;
      for (let i = 0; i < links.length; ++i) {
        if (i + 1 < k.points.length) place(links[i], k.points[i], k.points[i + 1], r);
        else links[i].visible = false;
      }
      k.joints.forEach((j, i) => {
        pose(joints[i], j.p);
        joints[i].quaternion.setFromUnitVectors(Y, new THREE.Vector3(...j.axis));
      });
      const p = origin(k.flange);
      pose(ee, p);
      pose(eeAxes, p);
      eeAxes.quaternion.copy(fromMatrix(k.flange));
      target.visible = targetAxes.visible = measured.visible = !!arm.target;
      if (arm.target) {
        pose(target, arm.target.position);
        pose(targetAxes, arm.target.position, arm.target.orientation);
      }
      if (arm.ee_pose) pose(measured, arm.ee_pose.position, arm.ee_pose.orientation);
      renderer.render(scene, camera);
      ++frames;
      return { position: p, matrix: k.flange };
    }

    /// Pixels of the last frame that are not the background: proof that WebGL drew.
    function drawnPixels() {
      const gl = renderer.getContext();
      const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
      const px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      let drawn = 0, colours = new Set();
      for (let i = 0; i < px.length; i += 4) {
        if (Math.abs(px[i] - 0xf7) + Math.abs(px[i + 1] - 0xf9) + Math.abs(px[i + 2] - 0xfb) > 24) {
          ++drawn;
          colours.add((px[i] >> 4) << 8 | (px[i + 1] >> 4) << 4 | (px[i + 2] >> 4));
        }
      }
      return { width: w, height: h, drawn, colours: colours.size };
    }

    return { update, drawnPixels, frames: () => frames };
  }

  return { forward, create };
})();
