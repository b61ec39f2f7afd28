use crate::Chart;
pub fn diagram_svg(_c: &Chart) -> String {
    String::new()
}
