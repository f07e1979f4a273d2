//! Rendering a heat map to SVG and PNG with the embedded font only.

use resilient_plot::{ColourBar, ColourScale, HeatMap, Marker, RGBColor, render_png, render_svg, write_figure};

const RED: RGBColor = RGBColor(200, 30, 30);
const BLUE: RGBColor = RGBColor(30, 30, 200);

fn two_cells() -> HeatMap {
    HeatMap {
        size: (600, 400),
        title: "two cells".into(),
        notes: vec![],
        x_label: "anomaly duration t_d (s)".into(),
        y_label: "replay delay τ (s)".into(),
        x: vec![1.0, 2.0],
        y: vec![0.5],
        cells: vec![RED, BLUE],
        legend: vec![("diverged".into(), RED)],
        colour_bar: Some(ColourBar {
            label: "max MSE".into(),
            scale: ColourScale::viridis(),
            low: -2.0,
            high: 1.0,
            log10: true,
        }),
        vertical_markers: vec![Marker { value: 1.2, label: "t_d* (Theorem 1)".into() }],
        horizontal_markers: vec![],
    }
}

#[test]
fn svg_holds_the_texts_and_png_the_cells() {
    let map = two_cells();
    let svg = render_svg(&map).unwrap();
    for text in ["two cells", "anomaly duration t_d (s)", "replay delay τ (s)", "diverged", "t_d* (Theorem 1)", "10⁻²"]
    {
        assert!(svg.contains(text), "{text} missing from the SVG");
    }
    let png = render_png(&map).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), (600, 400));
    let at = |x: usize, y: usize| {
        let k = 3 * (y * 600 + x);
        RGBColor(pixels[k], pixels[k + 1], pixels[k + 2])
    };
    // The chart spans x ≈ 84…358 px: the left cell around 150 px, the right one around 300 px.
    assert_eq!(at(150, 200), RED);
    assert_eq!(at(300, 200), BLUE);
    // Text was rasterised with the embedded font: the title row holds dark pixels.
    assert!((250..350).any(|x| (10..35).any(|y| at(x, y).0 < 100)));
}

#[test]
fn figures_are_written_atomically_side_by_side() {
    let dir = std::env::temp_dir().join(format!("resilient-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_figure(&two_cells(), &dir.join("map.svg"), &dir.join("map.png")).unwrap();
    assert!(std::fs::read_to_string(dir.join("map.svg")).unwrap().starts_with("<svg"));
    assert_eq!(&std::fs::read(dir.join("map.png")).unwrap()[1..4], b"PNG");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2, "no temporary file left");
    std::fs::remove_dir_all(&dir).unwrap();
}
