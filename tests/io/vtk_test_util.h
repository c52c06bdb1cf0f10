#pragma once
// Reading VTK files back with VTK's own XML readers (an independent parser), for the tests.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <string>

namespace forcechain::io::testing {

inline vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

/// The named array of the field data; a test failure (and nullptr) when it is missing.
inline vtkDataArray* array(vtkFieldData* data, const char* name) {
  auto* a = vtkDataArray::SafeDownCast(data->GetAbstractArray(name));
  EXPECT_NE(a, nullptr) << "no array " << name;
  return a;
}

}  // namespace forcechain::io::testing
