//! A grain's own state beyond its motion — its fluid sample and forces held over a coupling
//! interval, its Basset history, what the snapshot holds of a grain (`checkpoint::put_grain`)
//! its hop detector's state and its contacts with the surfaces, springs included — which goes
//! with it when it changes rank and which rank 0 gathers for a snapshot.

use super::*;
use crate::checkpoint::{Components, get_grain, put_grain};
use crate::contacts::SurfaceScene;
use crate::forces::held::HeldForce;
use crate::statistics::{Follow, Saltation};
use mpi::point_to_point::MatchedReceiveVec;
use saltus_kernels::persist::{Persist, Reader, Writer};
use saltus_kernels::surface::SurfaceContact;

/// Tag of the records' messages (the ghosts' and migration's tags lie below it).
const RECORDS: i32 = 64;

impl Ranks {
    /// The records of grains `ids` as they stand here, each after its id.
    pub(super) fn records(&self, world: &mut World, ids: impl Iterator<Item = u32>) -> Vec<u8> {
        let mut w = Writer::default();
        let mut q = world.query::<(Components, Option<&HeldForce>)>();
        let stats = world.get_resource::<Saltation>();
        for id in ids {
            let (grain, held) = q.get(world, self.entities[id as usize]).expect("every grain is an entity");
            w.u64(id as u64);
            put_grain(&mut w, grain);
            w.u64(held.is_some() as u64);
            if let Some(h) = held {
                h.put(&mut w);
            }
            w.u64(stats.is_some() as u64);
            if let Some(s) = stats {
                s.follow_of(id).cloned().put(&mut w);
            }
            // Its contacts with the surfaces, springs and damping as they stand.
            let touching = world.get_resource::<SurfaceScene>().map(|scene| scene.contacts_of(id).to_vec());
            w.u64(touching.is_some() as u64);
            if let Some(t) = touching {
                t.put(&mut w);
            }
        }
        w.0
    }

    /// Writes records (as [`Self::records`] made them) into the grains they name.
    pub(super) fn write_records(&self, world: &mut World, bytes: &[u8]) {
        let mut r = Reader::new(bytes);
        let read = |world: &mut World, r: &mut Reader| -> Result<(), String> {
            let id = r.u64()? as u32;
            let e = self.entities[id as usize];
            get_grain(world, e, r, id)?;
            if r.u64()? == 1 {
                let mut held = world.get_mut::<HeldForce>(e).ok_or(format!("grain {id} holds no forces here"))?;
                held.bypass_change_detection().get(r)?;
            }
            if r.u64()? == 1 {
                let mut follow: Option<Follow> = None;
                follow.get(r)?;
                world.get_resource_mut::<Saltation>().ok_or("no statistics here")?.set_follow(id, follow);
            }
            if r.u64()? == 1 {
                let mut touching: Vec<SurfaceContact> = Vec::new();
                touching.get(r)?;
                world.get_resource_mut::<SurfaceScene>().ok_or("no surfaces here")?.replace_contacts_of(id, touching);
            }
            Ok(())
        };
        while !r.finished() {
            // Every rank built the same scene, so a record that does not fit is a bug.
            read(world, &mut r).expect("a grain's record fits its entity");
        }
    }

    /// Sends the records of the grains that left this rank (`leaving`: id, the rank now
    /// owning it) to their new owners and writes those that arrive here. One message to
    /// each neighbouring brick and one from each, empty where no grain crossed. Collective.
    pub(super) fn move_records(&self, world: &mut World, leaving: &[(u32, usize)]) {
        let (px, py) = (self.bricks.px as isize, self.bricks.py as isize);
        let (rx, ry) = ((self.rank % self.bricks.px) as isize, (self.rank / self.bricks.px) as isize);
        let mut neighbours: Vec<usize> = (-1..=1)
            .flat_map(|dx| (-1..=1).map(move |dy| ((rx + dx).rem_euclid(px) + px * (ry + dy).rem_euclid(py)) as usize))
            .filter(|&n| n != self.rank)
            .collect();
        neighbours.sort_unstable();
        neighbours.dedup();
        let sends: Vec<Vec<u8>> = neighbours
            .iter()
            .map(|&n| {
                let ids = leaving.iter().filter(|l| l.1 == n).map(|l| l.0);
                self.records(world, ids)
            })
            .collect();
        debug_assert!(
            leaving.iter().all(|l| neighbours.contains(&l.1)),
            "a grain moves at most one brick between rebuilds"
        );
        let received: Vec<Vec<u8>> = mpi::request::scope(|scope| {
            let sent: Vec<_> = neighbours
                .iter()
                .zip(&sends)
                .map(|(&n, s)| self.comm.process_at_rank(n as i32).immediate_send_with_tag(scope, &s[..], RECORDS))
                .collect();
            let got = neighbours
                .iter()
                .map(|&n| {
                    let probed = self.comm.process_at_rank(n as i32).matched_probe_with_tag(RECORDS);
                    probed.matched_receive_vec::<u8>().0
                })
                .collect();
            for s in sent {
                s.wait();
            }
            got
        });
        for bytes in received {
            self.write_records(world, &bytes);
        }
    }
}
