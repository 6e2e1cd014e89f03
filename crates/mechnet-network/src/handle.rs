//! Typed references, resolved once in lowering: a [`Handle`] to a network, vehicle or road of
//! the module, and an [`OutputId`] or [`InputId`] of a vehicle model. Later stages follow
//! them and never look a name up again.

use std::marker::PhantomData;

use crate::ir::VehicleModel;
use crate::models::{Input, Output};

/// The position of a `T` in the module's list of them (its networks, vehicles or roads, in
/// source order), fixed when lowering resolves the name.
pub struct Handle<T> {
    index: u32,
    kind: PhantomData<fn() -> T>,
}

impl<T> Handle<T> {
    /// The handle of the `index`-th `T` of a list (lowering makes the module's).
    pub fn new(index: usize) -> Handle<T> {
        Handle { index: u32::try_from(index).expect("fewer than 2^32 declarations"), kind: PhantomData }
    }

    /// Its position in the module's list.
    pub fn index(self) -> usize {
        self.index as usize
    }
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Handle<T> {}

impl<T> PartialEq for Handle<T> {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}

impl<T> Eq for Handle<T> {}

impl<T> std::hash::Hash for Handle<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.index.hash(state);
    }
}

impl<T> PartialOrd for Handle<T> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Handle<T> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.index.cmp(&other.index)
    }
}

/// `#3`: the position alone (no type name, whose text the compiler does not promise, so that
/// what hashes a lowered item's `Debug` is the same with every toolchain).
impl<T> std::fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{}", self.index)
    }
}

/// A vehicle of the module.
pub type VehicleId = Handle<crate::ir::Vehicle>;
/// A road of the module.
pub type RoadId = Handle<crate::ir::Road>;
/// A network of the module.
pub type NetworkId = Handle<crate::ir::Network>;

/// An output of a vehicle model: its position in the model's description, which is also its
/// row in the model's state space.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct OutputId {
    model: VehicleModel,
    index: u16,
}

impl OutputId {
    /// The output of `model` named `name`.
    pub fn of(model: VehicleModel, name: &str) -> Option<OutputId> {
        let index = model.description().outputs.iter().position(|o| o.name == name)?;
        Some(OutputId { model, index: index as u16 })
    }

    /// Its row of the model's outputs.
    pub fn index(self) -> usize {
        usize::from(self.index)
    }

    /// The model it belongs to.
    pub fn model(self) -> VehicleModel {
        self.model
    }

    /// Its description: name, dimension, unit.
    pub fn description(self) -> &'static Output {
        &self.model.description().outputs[self.index()]
    }

    /// Its name, e.g. `zs_acc`.
    pub fn name(self) -> &'static str {
        self.description().name
    }
}

/// An input of a vehicle model: its position in the model's description, which is also its
/// column in the model's state space.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct InputId {
    model: VehicleModel,
    index: u16,
}

impl InputId {
    /// The input of `model` named `name`.
    pub fn of(model: VehicleModel, name: &str) -> Option<InputId> {
        let index = model.description().inputs.iter().position(|i| i.name == name)?;
        Some(InputId { model, index: index as u16 })
    }

    /// Its column of the model's inputs.
    pub fn index(self) -> usize {
        usize::from(self.index)
    }

    /// The model it belongs to.
    pub fn model(self) -> VehicleModel {
        self.model
    }

    /// Its description: name, feed, delay.
    pub fn description(self) -> &'static Input {
        &self.model.description().inputs[self.index()]
    }

    /// Its name, e.g. `zr`.
    pub fn name(self) -> &'static str {
        self.description().name
    }
}

impl VehicleModel {
    /// The output whose white-road RMS is J1.
    pub fn j1_output(self) -> OutputId {
        OutputId::of(self, self.description().j1).expect("a model's J1 output is one of its outputs")
    }

    /// The output whose white-road RMS, times the tyre stiffness, is J3.
    pub fn j3_output(self) -> OutputId {
        OutputId::of(self, self.description().j3).expect("a model's J3 output is one of its outputs")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_name_what_they_were_resolved_from() {
        for model in VehicleModel::ALL {
            let described = model.description();
            for (i, o) in described.outputs.iter().enumerate() {
                let id = OutputId::of(model, o.name).unwrap();
                assert_eq!((id.index(), id.name(), id.model()), (i, o.name, model));
            }
            for (i, input) in described.inputs.iter().enumerate() {
                let id = InputId::of(model, input.name).unwrap();
                assert_eq!((id.index(), id.name()), (i, input.name));
            }
            assert_eq!(model.j1_output().name(), described.j1);
            assert_eq!(model.j3_output().name(), described.j3);
            assert_eq!(OutputId::of(model, "no_such_output"), None);
        }
        let h: VehicleId = Handle::new(3);
        assert_eq!((h.index(), format!("{h:?}")), (3, "#3".to_owned()));
    }
}
