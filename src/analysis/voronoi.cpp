// placeholder: implemented by the analysis work in progress
