use super::*;

fn uavsim() -> ObjectModel {
    let fom = concat!(env!("CARGO_MANIFEST_DIR"), "/../federations/uavsim/UAVSim.xml");
    cb3a_fom::load_modules(&[fom]).unwrap()
}

#[test]
fn uavsim_classes_become_parseable_ipc_formats() {
    let s = schema(&uavsim());
    assert!(s.skipped.is_empty(), "{:?}", s.skipped);
    let pos = s.message("HLAobjectRoot.PositionUpdate").unwrap();
    assert_eq!(pos.name, "positionUpdate");
    assert_eq!(
        pos.format(),
        "{int, int, int, double, double, double, double, double, double, double, double}"
    );
    for m in &s.messages {
        let f = cb3a_ipc::parse_format(&m.format()).unwrap_or_else(|e| panic!("{}: {e}", m.name));
        assert_eq!(cb3a_ipc::parse_format(&f.to_string()).unwrap(), f);
    }
    // A variable array of records gets its count field; an enumeration its names.
    let route = s.message("HLAinteractionRoot.UpdateRoute").unwrap();
    assert!(route.format().contains(", int, <{"), "{}", route.format());
    let status = s.message("HLAobjectRoot.UAVStatus").unwrap();
    assert!(status.format().contains("{enum "), "{}", status.format());
}

#[test]
fn values_survive_the_trip_through_the_ipc_value() {
    use cb3a_fom::codec::Value as Fom;
    let s = schema(&uavsim());
    let route = s.message("HLAinteractionRoot.UpdateRoute").unwrap();
    let model = uavsim();
    let Fom::Record(mut wp) = cb3a_fom::codec::TypeCodec::new(&model, "Waypoint").unwrap().default_value()
    else {
        panic!("Waypoint is a record")
    };
    wp[0] = Fom::Int(17);
    wp[2] = Fom::Enum(3);
    wp[3] = Fom::Float(52.25);
    let second = Fom::Record(wp.clone());
    wp[0] = Fom::Int(18);
    let values = vec![Fom::Int(17), Fom::Array(vec![second, Fom::Record(wp)])];
    assert_eq!(route.fields.len(), 2);
    let v = route.to_ipc(4, 2, 9, &values).unwrap();
    let fmt = cb3a_ipc::parse_format(&route.format()).unwrap();
    let bytes = cb3a_ipc::marshal_to_vec(&fmt, &v, cb3a_ipc::ByteOrder::Little).unwrap();
    let back = cb3a_ipc::unmarshal(&fmt, &bytes, cb3a_ipc::ByteOrder::Little).unwrap();
    assert_eq!(route.from_ipc(&back).unwrap(), ([4, 2, 9], values));
}
