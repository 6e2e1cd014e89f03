//! Units and dimensions of the models' signals, by name, for headers and axes.

/// The SI unit of a model output, by name, for table and CSV headers and plot axes:
/// `m`, `m/s^2`, `rad`, `rad/s^2`, `N` (`None` for a name no model has).
pub fn output_unit(name: &str) -> Option<&'static str> {
    mechnet_network::models::any_output(name).map(|o| o.unit)
}

/// The SI unit of a model input, by name: road displacements (and modal road inputs such as
/// `heave`) in `m`, a body force in `N`, a body moment in `N*m` (`None` for a name no model
/// has).
pub fn input_unit(name: &str) -> Option<&'static str> {
    use mechnet_network::models::{any_input, any_mode};
    any_input(name).map(|i| i.unit()).or_else(|| any_mode(name).map(|_| "m"))
}

/// The unit of a frequency response from `input` to `output`: `m/m`, `(m/s^2)/m`.
pub fn response_unit(input: &str, output: &str) -> String {
    mechnet_network::models::gain_unit(output_unit(output).unwrap_or("SI"), input_unit(input).unwrap_or("SI"))
}

/// The physical dimension of a model output, by name (`None` for a name no model has).
pub fn output_dimension(name: &str) -> Option<mechnet_network::units::Dimension> {
    mechnet_network::models::any_output(name).map(|o| o.dimension)
}
