//! One logged instant: the per-step messages (joint states, wrenches, references, errors,
//! motors, the transforms) and, at the display rate, the 3-D scene's arrows and labels.

use super::*;

impl LogWriter {
    pub(super) fn write_raw(&mut self, channel: u16, t: f64) -> Result<()> {
        let ns = nanos(t);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        let buf = std::mem::take(&mut self.buf);
        let r = self.writer.write_to_known_channel(&header, &buf);
        self.buf = buf;
        r.map_err(|e| mcap_error(&self.path, e))
    }

    pub(super) fn write_proto<M: Encode>(&mut self, channel: u16, t: f64, msg: &M) -> Result<()> {
        self.buf.clear();
        msg.encode(&mut self.buf)
            .map_err(|e| log_error(&self.path, format!("cannot encode a message: {e}")))?;
        self.write_raw(channel, t)
    }

    /// Writes `/loads` and `/labels` for one instant: per link that carries arrows, one entity
    /// in that link's frame, locked to it, holding the link's arrows (its loads, then the
    /// reaction force of the joint whose child it is) and their labels. An entity is written
    /// empty when its link has nothing to draw, so an arrow that vanishes is cleared.
    pub(super) fn log_scene(&mut self, r: &StepResult) -> Result<()> {
        let t = r.time;
        let ts = stamp(t);
        let mut scene = std::mem::take(&mut self.scene_msg);
        let mut labels = std::mem::take(&mut self.labels_msg);
        if scene.entities.is_empty() {
            for &l in &self.scene_links {
                let name = &self.link_names[l];
                let entity = |kind: &str| fm::SceneEntity {
                    frame_id: name.clone(),
                    id: format!("{kind}/{name}"),
                    frame_locked: true,
                    ..Default::default()
                };
                scene.entities.push(entity("loads"));
                labels.entities.push(entity("labels"));
            }
        }
        for e in scene.entities.iter_mut().chain(labels.entities.iter_mut()) {
            e.timestamp = Some(ts);
            e.arrows.clear();
            e.texts.clear();
        }
        let scale = self.arrows;
        // A label sits beside its arrow's middle (the tips of a robot's reaction arrows crowd
        // together: they all carry the weight above); found in world axes (beside, seen from
        // a horizontal line of sight), then expressed in the link's frame.
        let tip = |at: &Vector3<f64>, f: &Vector3<f64>| {
            let side = f.cross(&Vector3::z());
            let side = if side.norm() > 1e-9 * f.norm() {
                side.normalize()
            } else {
                Vector3::x()
            };
            at + f * (0.5 * scale.m_per_n) + side * scale.head_diameter
        };
        // In link `l`'s frame: a point and a vector given in world axes.
        let local = |l: usize, p: &Vector3<f64>, v: &Vector3<f64>| {
            let pose = &r.link_poses[l];
            (
                pose.inverse_transform_point(&(*p).into()).coords,
                pose.rotation.inverse_transform_vector(v),
            )
        };
        for (k, l) in r.loads.iter().enumerate() {
            let e = self.scene_entity[l.link].expect("every load's link has an entity");
            let (at, f) = local(l.link, &l.point, &l.force);
            if let Some(a) = arrow(&at, &f, LOAD_COLOR, &scale) {
                scene.entities[e].arrows.push(a);
                let (text_at, _) = local(l.link, &tip(&l.point, &l.force), &l.force);
                labels.entities[e].texts.push(label(
                    &text_at,
                    format!(
                        "load {} on {} {:.2} N",
                        k + 1,
                        self.link_names[l.link],
                        l.force.norm()
                    ),
                    LOAD_COLOR,
                ));
            }
        }
        for (k, w) in r.wrenches.iter().enumerate() {
            let child = self.joint_child[k];
            let e = self.scene_entity[child].expect("every joint's child has an entity");
            let origin = r.link_poses[child].translation.vector;
            let (at, f) = local(child, &origin, &w.force_world);
            if let Some(a) = arrow(&at, &f, joint_color(k), &scale) {
                scene.entities[e].arrows.push(a);
                let (text_at, _) = local(child, &tip(&origin, &w.force_world), &f);
                labels.entities[e].texts.push(label(
                    &text_at,
                    format!(
                        "{} reaction on {} {:.2} N",
                        self.joints[k].2,
                        self.link_names[child],
                        w.force_world.norm()
                    ),
                    joint_color(k),
                ));
            }
        }
        for (i, w) in r.closures.iter().enumerate() {
            let Some((name, child, point)) = self.closures.get(i) else {
                break;
            };
            let child = *child;
            let e = self.scene_entity[child].expect("every closure's child has an entity");
            // The closure's origin, on the child link: where its force acts.
            let at_world = (r.link_poses[child] * nalgebra::Point3::from(*point)).coords;
            let (at, f) = local(child, &at_world, &w.force_world);
            if let Some(a) = arrow(&at, &f, CLOSURE_COLOR, &scale) {
                scene.entities[e].arrows.push(a);
                let (text_at, _) = local(child, &tip(&at_world, &w.force_world), &f);
                labels.entities[e].texts.push(label(
                    &text_at,
                    format!(
                        "closure {name} on {} {:.2} N",
                        self.link_names[child],
                        w.force_world.norm()
                    ),
                    CLOSURE_COLOR,
                ));
            }
        }
        let loads = self.channels.loads;
        let written = self.write_proto(loads, t, &scene);
        self.scene_msg = scene;
        written?;
        let ch = self.channels.labels;
        let written = self.write_proto(ch, t, &labels);
        self.labels_msg = labels;
        written
    }

    /// Writes the messages of one logged instant (`scene`: with the display channels).
    pub(super) fn log(
        &mut self,
        r: &StepResult,
        reference: Option<&[JointWrench]>,
        motion: Option<&[crate::dynamics::sim::JointState]>,
        lagrange: Option<(f64, f64)>,
        scene: bool,
    ) -> Result<()> {
        let t = r.time;
        // A chunk holds at most CHUNK_SPAN of logged time: what a killed run loses is the
        // chunk being written (`kinetostat recover` reads the finished ones, and the cut one to
        // its last complete block).
        match self.chunk_start {
            Some(t0) if t - t0 >= CHUNK_SPAN => {
                self.writer.flush().map_err(|e| mcap_error(&self.path, e))?;
                self.chunk_start = Some(t);
            }
            None => self.chunk_start = Some(t),
            _ => {}
        }
        if let Some(refit) = self.refit.as_mut().filter(|_| scene) {
            refit.bounds.grow(&refit.model, &r.link_poses);
        }
        // /tf
        let ts = stamp(t);
        let mut tf_msg = std::mem::take(&mut self.tf_msg);
        if tf_msg.transforms.is_empty() {
            tf_msg.transforms = self
                .link_names
                .iter()
                .enumerate()
                .filter(|(i, _)| !(*i == 0 && self.root_is_world))
                .map(|(_, name)| fm::FrameTransform {
                    timestamp: None,
                    parent_frame_id: "world".into(),
                    child_frame_id: name.clone(),
                    translation: None,
                    rotation: None,
                })
                .collect();
        }
        let first = usize::from(self.root_is_world);
        for (f, p) in tf_msg.transforms.iter_mut().zip(&r.link_poses[first..]) {
            f.timestamp = Some(ts);
            f.translation = Some(fvec(&p.translation.vector));
            f.rotation = Some(fquat(&p.rotation));
        }
        let tf = self.channels.tf;
        let written = self.write_proto(tf, t, &tf_msg);
        self.tf_msg = tf_msg;
        written?;
        if scene {
            self.log_scene(r)?;
        }
        // /joint_states
        let mut joints_msg =
            std::mem::replace(&mut self.joints_msg, JointStates { joints: Vec::new() });
        if joints_msg.joints.len() != r.joints.len() {
            joints_msg.joints = (0..r.joints.len())
                .map(|k| JointState {
                    name: self.joints[k].2.clone(),
                    position: 0.0,
                    velocity: 0.0,
                    acceleration: 0.0,
                    effort: 0.0,
                })
                .collect();
        }
        for (k, (m, s)) in joints_msg.joints.iter_mut().zip(&r.joints).enumerate() {
            m.position = s.position;
            m.velocity = s.velocity;
            m.acceleration = s.acceleration;
            m.effort = r.wrenches.get(k).map(|w| w.actuation).unwrap_or(0.0);
        }
        let js = self.channels.joint_states;
        let mut written = self.write_proto(js, t, &joints_msg);
        // /analytic/joint_states, /error/joint_states
        if let (Some((ca, ce)), Some(m), Some(refw), true) =
            (self.channels.motion, motion, reference, written.is_ok())
        {
            for (k, msg) in joints_msg.joints.iter_mut().enumerate() {
                msg.position = m[k].position;
                msg.velocity = m[k].velocity;
                msg.acceleration = m[k].acceleration;
                msg.effort = refw[k].actuation;
            }
            written = self.write_proto(ca, t, &joints_msg);
            if written.is_ok() {
                for (k, (msg, s)) in joints_msg.joints.iter_mut().zip(&r.joints).enumerate() {
                    msg.position = s.position - m[k].position;
                    msg.velocity = s.velocity - m[k].velocity;
                    msg.acceleration = s.acceleration - m[k].acceleration;
                    msg.effort = r.wrenches.get(k).map_or(0.0, |w| w.actuation) - refw[k].actuation;
                }
                written = self.write_proto(ce, t, &joints_msg);
            }
        }
        self.joints_msg = joints_msg;
        written?;
        // /impulse/<joint>, at an impact
        if !r.impulses.is_empty() {
            for k in 0..self.channels.impulse.len().min(r.impulses.len()) {
                let (kind, axis) = (self.joints[k].0, self.joints[k].1);
                let ch = self.channels.impulse[k];
                self.write_proto(ch, t, &Wrench::new(&r.impulses[k], kind, &axis))?;
            }
        }
        // /wrench/<joint>, /analytic/<joint>, /error/<joint>
        for k in 0..r.wrenches.len() {
            let (kind, axis) = (self.joints[k].0, self.joints[k].1);
            let ch = self.channels.wrench[k];
            self.write_proto(ch, t, &Wrench::new(&r.wrenches[k], kind, &axis))?;
        }
        // /wrench/<closure>, /analytic/<closure>, /error/<closure>
        let nj = r.wrenches.len();
        let fixed = crate::model::JointKind::Fixed;
        for (i, w) in r.closures.iter().enumerate() {
            let Some(&(ch, refs)) = self.channels.closure.get(i) else {
                break;
            };
            self.write_proto(ch, t, &Wrench::new(w, fixed, &Vector3::x()))?;
            if let (Some((ca, ce)), Some(e)) = (refs, reference.and_then(|x| x.get(nj + i))) {
                let diff = JointWrench {
                    force: w.force - e.force,
                    torque: w.torque - e.torque,
                    force_world: w.force_world - e.force_world,
                    torque_world: w.torque_world - e.torque_world,
                    actuation: 0.0,
                    limit: 0.0,
                };
                self.write_proto(ca, t, &Wrench::new(e, fixed, &Vector3::x()))?;
                self.write_proto(ce, t, &Wrench::new(&diff, fixed, &Vector3::x()))?;
            }
        }
        if let Some(refw) = reference {
            for (j, e) in refw.iter().enumerate().take(nj) {
                let (kind, axis) = (self.joints[j].0, self.joints[j].1);
                let s = &r.wrenches[j];
                let diff = JointWrench {
                    force: s.force - e.force,
                    torque: s.torque - e.torque,
                    force_world: s.force_world - e.force_world,
                    torque_world: s.torque_world - e.torque_world,
                    actuation: s.actuation - e.actuation,
                    limit: s.limit - e.limit,
                };
                if let (Some(ca), Some(ce)) = (self.channels.analytic[j], self.channels.error[j]) {
                    self.write_proto(ca, t, &Wrench::new(e, kind, &axis))?;
                    self.write_proto(ce, t, &Wrench::new(&diff, kind, &axis))?;
                }
            }
        }
        // /actuator/<joint>
        for k in 0..self.channels.actuator.len() {
            let ActuatorChannel {
                joint: j,
                channel,
                linear,
            } = self.channels.actuator[k];
            let Some(Some(m)) = r.motors.get(j) else {
                continue;
            };
            let friction = r.friction.get(j).copied().unwrap_or(0.0);
            if linear {
                self.write_proto(channel, t, &messages::LinearActuator::new(m, friction))?;
            } else {
                self.write_proto(channel, t, &messages::Actuator::new(m, friction))?;
            }
        }
        if let (Some((m12, f23)), Some((ca, ce)), Some(aj)) =
            (lagrange, self.channels.lagrange, self.lagrange_joints)
        {
            let (sm, sf) = (r.wrenches[aj.0].actuation, r.wrenches[aj.1].actuation);
            self.write_proto(ca, t, &Efforts { m12, f23 })?;
            self.write_proto(
                ce,
                t,
                &Efforts {
                    m12: sm - m12,
                    f23: sf - f23,
                },
            )?;
        }
        Ok(())
    }

    /// Finishes the file (summary, indexes) and returns the number of messages written.
    pub(super) fn finish(mut self) -> Result<u64> {
        self.writer
            .finish()
            .map_err(|e| mcap_error(&self.path, e))?;
        // The layout framed on where the run went, if it left the box the layout was made for.
        if let Some(mut refit) = self.refit.take()
            && (refit.bounds.min != refit.made_for.min || refit.bounds.max != refit.made_for.max)
        {
            crate::output::layout::refit_view(&mut refit.layout, &refit.bounds);
            let text = serde_json::to_string_pretty(&refit.layout).expect("a layout is JSON");
            std::fs::write(&refit.file, text + "\n").map_err(|e| {
                log_error(
                    &self.path,
                    format!("cannot write the layout {}: {e}", refit.file.display()),
                )
            })?;
        }
        Ok(self.messages)
    }
}
