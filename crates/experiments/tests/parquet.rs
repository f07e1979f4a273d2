//! The Parquet copy of a sweep table (feature `parquet`).
#![cfg(feature = "parquet")]

use arrow_array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use resilient_experiments::sweep::SweepTable;

const CSV: &str = "run,duration,channels,converged,diverged_at,diverged_state,end_time,max_abs_state,tail_error,mse1,steps\n\
0,0.25,1;2,true,,,15,3.5,0.01,0.5,15000\n\
1,0.5,3,false,2.9,x3_1,2.9,1000001,,7.25,2900\n";

#[test]
fn parquet_holds_the_typed_table_and_is_deterministic() {
    let table = SweepTable::parse(CSV, "test").unwrap();
    let bytes = table.to_parquet().unwrap();
    assert_eq!(bytes, table.to_parquet().unwrap(), "the same table gives the same bytes");
    let path = std::env::temp_dir().join(format!("resilient-parquet-{}.parquet", std::process::id()));
    std::fs::write(&path, &bytes).unwrap();
    let file = std::fs::File::open(&path).unwrap();
    let batches: Vec<_> =
        ParquetRecordBatchReaderBuilder::try_new(file).unwrap().build().unwrap().collect::<Result<_, _>>().unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(batches.len(), 1);
    let batch = &batches[0];
    assert_eq!(batch.num_rows(), 2);
    let column = |name: &str| batch.column(batch.schema().index_of(name).unwrap()).clone();
    let runs = column("run");
    assert_eq!(runs.as_any().downcast_ref::<UInt64Array>().unwrap().values(), &[0, 1]);
    let duration = column("duration");
    assert_eq!(duration.as_any().downcast_ref::<Float64Array>().unwrap().values(), &[0.25, 0.5]);
    let converged = column("converged");
    let converged = converged.as_any().downcast_ref::<BooleanArray>().unwrap();
    assert!(converged.value(0) && !converged.value(1));
    let diverged_at = column("diverged_at");
    let diverged_at = diverged_at.as_any().downcast_ref::<Float64Array>().unwrap();
    assert!(diverged_at.is_null(0) && diverged_at.value(1) == 2.9);
    let channels = column("channels");
    assert_eq!(channels.as_any().downcast_ref::<StringArray>().unwrap().value(0), "1;2");
    let state = column("diverged_state");
    let state = state.as_any().downcast_ref::<StringArray>().unwrap();
    assert!(state.is_null(0) && state.value(1) == "x3_1");
}
