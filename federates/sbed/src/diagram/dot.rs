use crate::Chart;
pub fn diagram_dot(_c: &Chart) -> String {
    String::new()
}
