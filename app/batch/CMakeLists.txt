# app/batch
