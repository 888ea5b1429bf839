//! Photons as the photon pass stores them: already in the photon map's compact form, 20 bytes
//! a photon (a position and a [`PhotonRecord`]), appended chunk by chunk as the pass finishes
//! them, so that a pass never holds its photons as 48-byte [`Photon`]s beyond the chunks in
//! flight. The map is then built over the same memory ([`crate::photon::map::PhotonMap::from_stored`]).
//!
//! A record's power is encoded against a unit chosen from the largest power it is stored with
//! ([`PowerUnit`]), which for the whole map is known only when the pass ends. So each chunk is
//! encoded against its own unit, a power of two, and [`PhotonStore::finish`] moves the records
//! of every chunk to the largest unit, exactly (only powers below 2⁻²⁹ of the largest are
//! rounded again).

use super::Photon;
use super::record::{PhotonRecord, PowerUnit};
use crate::geometry::Vec3;
use rayon::prelude::*;

/// A photon as the kd-tree's build moves it: its position in the first three values, and two
/// values the tree carries along unread (the bits of the photon's record). Plain `f32`s, so
/// that the slots turn into the leaf blocks' `f32`s in place ([`Vec::into_flattened`]); moving
/// a float never changes its bits. Defined here, where photons are stored in it, so that the
/// map reads the store and not the other way round.
pub(crate) type Slot = [f32; 5];

/// Bytes a photon takes in a store: what the finished map keeps of it too.
pub const BYTES_PER_STORED_PHOTON: usize = size_of::<Slot>();

/// A chunk of photons encoded against its own unit, ready to be appended to a store.
#[derive(Clone, Debug, Default)]
pub struct EncodedChunk {
    slots: Vec<Slot>,
    unit: Option<PowerUnit>,
    objects: Vec<u32>,
}

impl EncodedChunk {
    /// Encodes `photons` (and, if `objects` is given, the object each landed on) against a
    /// unit of their own.
    pub fn encode(photons: &[Photon], objects: Option<&[u32]>) -> Self {
        let largest = photons
            .iter()
            .map(|p| p.power.max_element())
            .filter(|c| c.is_finite())
            .fold(0.0, f32::max);
        let unit = PowerUnit::for_largest(largest);
        Self {
            slots: photons.iter().map(|p| slot(p, unit)).collect(),
            unit: (!photons.is_empty()).then_some(unit),
            objects: objects.map(<[u32]>::to_vec).unwrap_or_default(),
        }
    }
}

/// The slot of `photon`: its position, then its record's bits.
fn slot(photon: &Photon, unit: PowerUnit) -> Slot {
    let [a, b] = PhotonRecord::encode(photon.power, photon.direction, unit).to_bits();
    let p = photon.position;
    [p.x, p.y, p.z, f32::from_bits(a), f32::from_bits(b)]
}

/// The record held in a slot.
#[inline]
pub(crate) fn record_of(slot: &Slot) -> PhotonRecord {
    PhotonRecord::from_bits([slot[3].to_bits(), slot[4].to_bits()])
}

/// Photons being stored by a pass: chunks appended in order.
#[derive(Clone, Debug, Default)]
pub struct PhotonStore {
    slots: Vec<Slot>,
    /// Where each chunk's run of slots starts, and the unit it was encoded against.
    runs: Vec<(usize, PowerUnit)>,
    objects: Vec<u32>,
}

impl PhotonStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a chunk after those appended before.
    pub fn append(&mut self, chunk: EncodedChunk) {
        if let Some(unit) = chunk.unit {
            self.runs.push((self.slots.len(), unit));
            self.slots.extend_from_slice(&chunk.slots);
            self.objects.extend_from_slice(&chunk.objects);
        }
    }

    /// Photons stored so far.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no photon was stored.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Moves every chunk's records to the largest unit: the photons as the map takes them.
    pub fn finish(self) -> StoredPhotons {
        let Self {
            mut slots,
            runs,
            objects,
        } = self;
        let unit = runs
            .iter()
            .map(|&(_, u)| u)
            .reduce(|a, b| if b > a { b } else { a })
            .unwrap_or_default();
        let ends = runs.iter().skip(1).map(|&(s, _)| s).chain([slots.len()]);
        let mut rest = &mut slots[..];
        let mut parts = Vec::with_capacity(runs.len());
        let mut at = 0;
        for (&(start, from), end) in runs.iter().zip(ends) {
            debug_assert_eq!(start, at);
            let (part, tail) = rest.split_at_mut(end - start);
            parts.push((part, from));
            rest = tail;
            at = end;
        }
        parts.into_par_iter().for_each(|(part, from)| {
            if from != unit {
                for s in part.iter_mut() {
                    let [a, b] = record_of(s).in_unit(from, unit).to_bits();
                    s[3] = f32::from_bits(a);
                    s[4] = f32::from_bits(b);
                }
            }
        });
        StoredPhotons {
            slots,
            unit,
            objects,
        }
    }
}

/// A pass's photons, all encoded against one unit: what a map is built over.
#[derive(Clone, Debug, Default)]
pub struct StoredPhotons {
    pub(crate) slots: Vec<Slot>,
    pub(crate) unit: PowerUnit,
    objects: Vec<u32>,
}

impl StoredPhotons {
    /// `photons` encoded as a pass would store them (one unit for all).
    pub fn from_photons(photons: &[Photon]) -> Self {
        let mut store = PhotonStore::new();
        store.append(EncodedChunk::encode(photons, None));
        store.finish()
    }

    /// Number of photons.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Photon `index` as stored: exact position, power within 2⁻¹¹, direction within a degree.
    pub fn photon(&self, index: usize) -> Photon {
        let s = &self.slots[index];
        let record = record_of(s);
        Photon {
            position: Vec3::new(s[0], s[1], s[2]),
            direction: record.direction(),
            power: record.power(self.unit),
        }
    }

    /// Every photon as stored, in order.
    pub fn iter(&self) -> impl Iterator<Item = Photon> + '_ {
        (0..self.len()).map(|i| self.photon(i))
    }

    /// The object each photon landed on, if the pass kept them (for illumination maps), else
    /// empty.
    pub fn objects(&self) -> &[u32] {
        &self.objects
    }

    /// Frees the objects (once the illumination maps, their only reader, are built), so that
    /// the map build does not hold them beside its own peak.
    pub fn drop_objects(&mut self) {
        self.objects = Vec::new();
    }

    /// Bytes held (the slots' capacity and the objects).
    pub fn heap_bytes(&self) -> usize {
        self.slots.capacity() * size_of::<Slot>() + self.objects.capacity() * size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;
    use crate::sampling::{Rng, uniform_sphere};

    fn photons(n: usize, scale: f32, seed: u64) -> Vec<Photon> {
        let mut rng = Rng::for_item(seed, 1, 2);
        (0..n)
            .map(|i| Photon {
                position: Vec3::new(i as f32, rng.next_f32(), -1.0),
                direction: uniform_sphere(rng.next_f32(), rng.next_f32()),
                power: Rgb::new(rng.next_f32(), rng.next_f32(), 0.5) * scale,
            })
            .collect()
    }

    #[test]
    fn a_slot_is_the_twenty_bytes_the_map_keeps() {
        assert_eq!(BYTES_PER_STORED_PHOTON, 20);
    }

    #[test]
    fn chunks_of_different_units_end_in_the_one_a_single_encoding_gives() {
        // Three chunks whose brightest photons differ by factors of a thousand: stored chunk by
        // chunk, every photon decodes to what encoding them all at once gives.
        let parts = [
            photons(100, 1e-3, 1),
            photons(50, 1.0, 2),
            photons(70, 1e-6, 3),
        ];
        let mut store = PhotonStore::new();
        for p in &parts {
            store.append(EncodedChunk::encode(p, None));
        }
        store.append(EncodedChunk::encode(&[], None));
        let stored = store.finish();
        let all: Vec<Photon> = parts.concat();
        let at_once = StoredPhotons::from_photons(&all);
        assert_eq!(stored.len(), all.len());
        assert_eq!(stored.unit, at_once.unit);
        for (i, original) in all.iter().enumerate() {
            let (a, b) = (stored.photon(i), at_once.photon(i));
            assert_eq!(a.position, original.position);
            assert_eq!(a.direction, b.direction);
            // Exact unless below the largest unit's normal range, then within its quantum.
            let quantum = 2f32.powi(-24) * stored.unit.0;
            assert!((a.power - b.power).abs().max_element() <= quantum, "{i}");
            let error = (a.power - all[i].power).abs().max_element();
            assert!(
                error <= all[i].power.max_element() / 2048.0 + quantum,
                "{i}"
            );
        }
    }

    #[test]
    fn objects_are_kept_in_order_when_asked_for() {
        let p = photons(3, 1.0, 4);
        let mut store = PhotonStore::new();
        store.append(EncodedChunk::encode(&p, Some(&[7, 8, 9])));
        store.append(EncodedChunk::encode(&p[..1], Some(&[2])));
        let stored = store.finish();
        assert_eq!(stored.objects(), &[7, 8, 9, 2]);
        assert!(StoredPhotons::from_photons(&p).objects().is_empty());
    }
}
